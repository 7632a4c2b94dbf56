/* Binary frames between the whole-body layer and a joint controller. Little-endian, packed byte by byte
 * (no struct overlay, so layout does not depend on the compiler). CRC-16/CCITT-FALSE (poly 0x1021, init
 * 0xFFFF) over every byte before the CRC.
 *
 * Command frame (whole-body layer -> joint), 30 bytes:
 *   0 magic 0xD3 | 1 version 1 | 2 type 0x01 | 3 joint id | 4-5 seq (uint16) | 6 mode | 7 flags
 *   8-11 q_ref (int32 Q8.24 rad) | 12-15 dq_ref (Q16.16 rad/s) | 16-19 tau_ref (Q16.16 Nm)
 *   20-23 P (Q16.16 A/rad) | 24-27 D (Q16.16 A/(rad/s)) | 28-29 CRC
 *   flags bit 0: clear latched faults; bit 1: gear-friction compensation (CURRENT_TORQUE only); other
 *   bits must be 0 (out of range otherwise).
 * State frame (joint -> whole-body layer), 36 bytes:
 *   0 magic 0xD3 | 1 version 1 | 2 type 0x02 | 3 joint id | 4-5 echoed seq of the command in force
 *   6 mode in force | 7 configuration error (dmc_fw_config_error, 0: OK) | 8-11 q (Q8.24) | 12-15 dq (Q16.16) | 16-19 i measured (Q16.16 A)
 *   20-23 tau estimate Kt r i (Q16.16 Nm) | 24-25 active limits | 26-27 faults
 *   28-29 rejected-frame count | 30-33 tick counter | 34-35 CRC
 */
#ifndef DMC_FW_PROTOCOL_H
#define DMC_FW_PROTOCOL_H

#include <stddef.h>
#include <stdint.h>

#include "joint_controller.h"

#ifdef __cplusplus
extern "C" {
#endif

#define DMC_FW_FRAME_MAGIC 0xD3u
#define DMC_FW_PROTOCOL_VERSION 1u
#define DMC_FW_TYPE_COMMAND 0x01u
#define DMC_FW_TYPE_STATE 0x02u
#define DMC_FW_COMMAND_FRAME_SIZE 30u
#define DMC_FW_STATE_FRAME_SIZE 36u
#define DMC_FW_FLAG_CLEAR_FAULTS 0x01u
#define DMC_FW_FLAG_FRICTION_COMP 0x02u
#define DMC_FW_FLAGS_KNOWN (DMC_FW_FLAG_CLEAR_FAULTS | DMC_FW_FLAG_FRICTION_COMP)

typedef struct {
  uint8_t joint_id;
  uint16_t seq;
  uint8_t mode;
  uint8_t config_error; /* why DMC_FW_FAULT_CONFIG latched (dmc_fw_config_error; was reserved 0: old
                           senders read as OK) */
  uint16_t limits;
  uint16_t faults;
  uint16_t rejected;
  uint32_t tick;
  int32_t q_q24;
  int32_t dq_q16;
  int32_t i_q16;
  int32_t tau_q16;
} dmc_fw_state_frame;

uint16_t dmc_fw_crc16(const uint8_t* data, size_t len);

/* Encode a command for joint `joint_id`; returns DMC_FW_COMMAND_FRAME_SIZE, or 0 if cap is too small. */
size_t dmc_fw_encode_command(const dmc_fw_command* cmd, uint8_t joint_id, uint8_t* buf, size_t cap);

/* Parse a command frame's bytes (length, header, CRC; not the ranges or the sequence): DMC_FW_RX_OK or the
 * reason it was rejected. *joint_id receives the addressed joint. */
dmc_fw_rx_result dmc_fw_decode_command(const uint8_t* frame, size_t len, dmc_fw_command* cmd, uint8_t* joint_id);

/* Encode / decode a state frame. decode returns DMC_FW_RX_OK or the reason. */
size_t dmc_fw_encode_state(const dmc_fw_state_frame* st, uint8_t* buf, size_t cap);
dmc_fw_rx_result dmc_fw_decode_state(const uint8_t* frame, size_t len, dmc_fw_state_frame* st);

#ifdef __cplusplus
}
#endif

#endif /* DMC_FW_PROTOCOL_H */
