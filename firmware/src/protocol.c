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

/* CRC-16/CCITT-FALSE, a byte at a time from a 256-entry table (512 bytes of flash): two frames cross the
 * controller every 80 ticks, and the nibble table's two lookups per byte cost 5 instructions per tick of
 * the budget. Entry k is the CRC register after shifting the byte k through the polynomial 0x1021 (the
 * table is checked against the bitwise definition by the host tests). */
static const uint16_t crc_table[256] = {
    0x0000u, 0x1021u, 0x2042u, 0x3063u, 0x4084u, 0x50A5u, 0x60C6u, 0x70E7u,
    0x8108u, 0x9129u, 0xA14Au, 0xB16Bu, 0xC18Cu, 0xD1ADu, 0xE1CEu, 0xF1EFu,
    0x1231u, 0x0210u, 0x3273u, 0x2252u, 0x52B5u, 0x4294u, 0x72F7u, 0x62D6u,
    0x9339u, 0x8318u, 0xB37Bu, 0xA35Au, 0xD3BDu, 0xC39Cu, 0xF3FFu, 0xE3DEu,
    0x2462u, 0x3443u, 0x0420u, 0x1401u, 0x64E6u, 0x74C7u, 0x44A4u, 0x5485u,
    0xA56Au, 0xB54Bu, 0x8528u, 0x9509u, 0xE5EEu, 0xF5CFu, 0xC5ACu, 0xD58Du,
    0x3653u, 0x2672u, 0x1611u, 0x0630u, 0x76D7u, 0x66F6u, 0x5695u, 0x46B4u,
    0xB75Bu, 0xA77Au, 0x9719u, 0x8738u, 0xF7DFu, 0xE7FEu, 0xD79Du, 0xC7BCu,
    0x48C4u, 0x58E5u, 0x6886u, 0x78A7u, 0x0840u, 0x1861u, 0x2802u, 0x3823u,
    0xC9CCu, 0xD9EDu, 0xE98Eu, 0xF9AFu, 0x8948u, 0x9969u, 0xA90Au, 0xB92Bu,
    0x5AF5u, 0x4AD4u, 0x7AB7u, 0x6A96u, 0x1A71u, 0x0A50u, 0x3A33u, 0x2A12u,
    0xDBFDu, 0xCBDCu, 0xFBBFu, 0xEB9Eu, 0x9B79u, 0x8B58u, 0xBB3Bu, 0xAB1Au,
    0x6CA6u, 0x7C87u, 0x4CE4u, 0x5CC5u, 0x2C22u, 0x3C03u, 0x0C60u, 0x1C41u,
    0xEDAEu, 0xFD8Fu, 0xCDECu, 0xDDCDu, 0xAD2Au, 0xBD0Bu, 0x8D68u, 0x9D49u,
    0x7E97u, 0x6EB6u, 0x5ED5u, 0x4EF4u, 0x3E13u, 0x2E32u, 0x1E51u, 0x0E70u,
    0xFF9Fu, 0xEFBEu, 0xDFDDu, 0xCFFCu, 0xBF1Bu, 0xAF3Au, 0x9F59u, 0x8F78u,
    0x9188u, 0x81A9u, 0xB1CAu, 0xA1EBu, 0xD10Cu, 0xC12Du, 0xF14Eu, 0xE16Fu,
    0x1080u, 0x00A1u, 0x30C2u, 0x20E3u, 0x5004u, 0x4025u, 0x7046u, 0x6067u,
    0x83B9u, 0x9398u, 0xA3FBu, 0xB3DAu, 0xC33Du, 0xD31Cu, 0xE37Fu, 0xF35Eu,
    0x02B1u, 0x1290u, 0x22F3u, 0x32D2u, 0x4235u, 0x5214u, 0x6277u, 0x7256u,
    0xB5EAu, 0xA5CBu, 0x95A8u, 0x8589u, 0xF56Eu, 0xE54Fu, 0xD52Cu, 0xC50Du,
    0x34E2u, 0x24C3u, 0x14A0u, 0x0481u, 0x7466u, 0x6447u, 0x5424u, 0x4405u,
    0xA7DBu, 0xB7FAu, 0x8799u, 0x97B8u, 0xE75Fu, 0xF77Eu, 0xC71Du, 0xD73Cu,
    0x26D3u, 0x36F2u, 0x0691u, 0x16B0u, 0x6657u, 0x7676u, 0x4615u, 0x5634u,
    0xD94Cu, 0xC96Du, 0xF90Eu, 0xE92Fu, 0x99C8u, 0x89E9u, 0xB98Au, 0xA9ABu,
    0x5844u, 0x4865u, 0x7806u, 0x6827u, 0x18C0u, 0x08E1u, 0x3882u, 0x28A3u,
    0xCB7Du, 0xDB5Cu, 0xEB3Fu, 0xFB1Eu, 0x8BF9u, 0x9BD8u, 0xABBBu, 0xBB9Au,
    0x4A75u, 0x5A54u, 0x6A37u, 0x7A16u, 0x0AF1u, 0x1AD0u, 0x2AB3u, 0x3A92u,
    0xFD2Eu, 0xED0Fu, 0xDD6Cu, 0xCD4Du, 0xBDAAu, 0xAD8Bu, 0x9DE8u, 0x8DC9u,
    0x7C26u, 0x6C07u, 0x5C64u, 0x4C45u, 0x3CA2u, 0x2C83u, 0x1CE0u, 0x0CC1u,
    0xEF1Fu, 0xFF3Eu, 0xCF5Du, 0xDF7Cu, 0xAF9Bu, 0xBFBAu, 0x8FD9u, 0x9FF8u,
    0x6E17u, 0x7E36u, 0x4E55u, 0x5E74u, 0x2E93u, 0x3EB2u, 0x0ED1u, 0x1EF0u,
};

uint16_t dmc_fw_crc16(const uint8_t* data, size_t len) {
  uint32_t crc = 0xFFFFu; /* unsigned 32-bit arithmetic: no promotion to int */
  for (size_t i = 0; i < len; ++i) crc = ((crc << 8) & 0xFFFFu) ^ crc_table[((crc >> 8) ^ data[i]) & 0xFFu];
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
  b[7] = s->config_error;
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
  s->config_error = f[7];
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
