/* Command and state frames (layout: protocol.h). Bytes are packed one by one, so the layout is the same
 * whatever the compiler, endianness or struct padding. */
#include "dmc_fw/protocol.h"

static void put16(uint8_t* p, uint16_t v) {
  p[0] = (uint8_t)(v & 0xFFu);
  p[1] = (uint8_t)(v >> 8);
}
static void put32(uint8_t* p, uint32_t v) {
  put16(p, (uint16_t)(v & 0xFFFFu));
  put16(p + 2, (uint16_t)(v >> 16));
}
static uint16_t get16(const uint8_t* p) { return (uint16_t)(p[0] | (uint16_t)(p[1] << 8)); }
static uint32_t get32(const uint8_t* p) { return (uint32_t)get16(p) | ((uint32_t)get16(p + 2) << 16); }
/* Two's-complement reinterpretation without implementation-defined conversions. */
static int32_t as_i32(uint32_t v) {
  return v <= 0x7FFFFFFFu ? (int32_t)v : (int32_t)(v - 0x80000000u) + INT32_MIN;
}
static uint32_t as_u32(int32_t v) { return (uint32_t)v; } /* well defined: modulo 2^32 */

/* CRC-16/CCITT-FALSE, four bits at a time from a 16-entry table (32 bytes of flash, ~5x fewer
 * instructions per byte than the bitwise loop). Entry k is the CRC register after shifting the nibble k
 * through the polynomial 0x1021. */
static const uint16_t crc_nibble[16] = {0x0000u, 0x1021u, 0x2042u, 0x3063u, 0x4084u, 0x50A5u, 0x60C6u, 0x70E7u,
                                        0x8108u, 0x9129u, 0xA14Au, 0xB16Bu, 0xC18Cu, 0xD1ADu, 0xE1CEu, 0xF1EFu};

uint16_t dmc_fw_crc16(const uint8_t* data, size_t len) {
  uint32_t crc = 0xFFFFu; /* unsigned 32-bit arithmetic: no promotion to int */
  for (size_t i = 0; i < len; ++i) {
    crc = ((crc << 4) & 0xFFFFu) ^ crc_nibble[((crc >> 12) ^ ((uint32_t)data[i] >> 4)) & 0xFu];
    crc = ((crc << 4) & 0xFFFFu) ^ crc_nibble[((crc >> 12) ^ (uint32_t)data[i]) & 0xFu];
  }
  return (uint16_t)crc;
}

static dmc_fw_rx_result check_header(const uint8_t* f, size_t len, size_t size, uint8_t type) {
  if (f == NULL || len != size) return DMC_FW_RX_BAD_LENGTH;
  if (f[0] != DMC_FW_FRAME_MAGIC || f[1] != DMC_FW_PROTOCOL_VERSION || f[2] != type) return DMC_FW_RX_BAD_HEADER;
  if (dmc_fw_crc16(f, size - 2) != get16(f + size - 2)) return DMC_FW_RX_BAD_CRC;
  return DMC_FW_RX_OK;
}

size_t dmc_fw_encode_command(const dmc_fw_command* c, uint8_t joint_id, uint8_t* b, size_t cap) {
  if (b == NULL || cap < DMC_FW_COMMAND_FRAME_SIZE) return 0;
  b[0] = DMC_FW_FRAME_MAGIC;
  b[1] = DMC_FW_PROTOCOL_VERSION;
  b[2] = DMC_FW_TYPE_COMMAND;
  b[3] = joint_id;
  put16(b + 4, c->seq);
  b[6] = c->mode;
  b[7] = c->flags;
  put32(b + 8, as_u32(c->q_ref_q24));
  put32(b + 12, as_u32(c->dq_ref_q16));
  put32(b + 16, as_u32(c->tau_ref_q16));
  put32(b + 20, as_u32(c->kp_q16));
  put32(b + 24, as_u32(c->kd_q16));
  put16(b + 28, dmc_fw_crc16(b, 28));
  return DMC_FW_COMMAND_FRAME_SIZE;
}

dmc_fw_rx_result dmc_fw_decode_command(const uint8_t* f, size_t len, dmc_fw_command* c, uint8_t* joint_id) {
  const dmc_fw_rx_result r = check_header(f, len, DMC_FW_COMMAND_FRAME_SIZE, DMC_FW_TYPE_COMMAND);
  if (r != DMC_FW_RX_OK) return r;
  *joint_id = f[3];
  c->seq = get16(f + 4);
  c->mode = f[6];
  c->flags = f[7];
  c->q_ref_q24 = as_i32(get32(f + 8));
  c->dq_ref_q16 = as_i32(get32(f + 12));
  c->tau_ref_q16 = as_i32(get32(f + 16));
  c->kp_q16 = as_i32(get32(f + 20));
  c->kd_q16 = as_i32(get32(f + 24));
  return DMC_FW_RX_OK;
}

size_t dmc_fw_encode_state(const dmc_fw_state_frame* s, uint8_t* b, size_t cap) {
  if (b == NULL || cap < DMC_FW_STATE_FRAME_SIZE) return 0;
  b[0] = DMC_FW_FRAME_MAGIC;
  b[1] = DMC_FW_PROTOCOL_VERSION;
  b[2] = DMC_FW_TYPE_STATE;
  b[3] = s->joint_id;
  put16(b + 4, s->seq);
  b[6] = s->mode;
  b[7] = 0;
  put32(b + 8, as_u32(s->q_q24));
  put32(b + 12, as_u32(s->dq_q16));
  put32(b + 16, as_u32(s->i_q16));
  put32(b + 20, as_u32(s->tau_q16));
  put16(b + 24, s->limits);
  put16(b + 26, s->faults);
  put16(b + 28, s->rejected);
  put32(b + 30, s->tick);
  put16(b + 34, dmc_fw_crc16(b, 34));
  return DMC_FW_STATE_FRAME_SIZE;
}

dmc_fw_rx_result dmc_fw_decode_state(const uint8_t* f, size_t len, dmc_fw_state_frame* s) {
  const dmc_fw_rx_result r = check_header(f, len, DMC_FW_STATE_FRAME_SIZE, DMC_FW_TYPE_STATE);
  if (r != DMC_FW_RX_OK) return r;
  s->joint_id = f[3];
  s->seq = get16(f + 4);
  s->mode = f[6];
  s->q_q24 = as_i32(get32(f + 8));
  s->dq_q16 = as_i32(get32(f + 12));
  s->i_q16 = as_i32(get32(f + 16));
  s->tau_q16 = as_i32(get32(f + 20));
  s->limits = get16(f + 24);
  s->faults = get16(f + 26);
  s->rejected = get16(f + 28);
  s->tick = get32(f + 30);
  return DMC_FW_RX_OK;
}
