/* libFuzzer target: arbitrary bytes into the command and state decoders and into dmc_fw_receive.
 * Invariants: no crash or UB (ASan/UBSan), decoders accept only well-formed frames, and an accepted
 * command leaves the controller's references inside the configured limits. */
#include <stdint.h>
#include <stdlib.h>

#include "dmc_fw/config_host.h"
#include "dmc_fw/protocol.h"

static dmc_fw_config g_cfg;
static int g_ready;

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (!g_ready) {
    dmc_fw_physical_config p;
    dmc_fw_physical_defaults(&p);
    char err[128];
    if (dmc_fw_config_from_physical(&p, &g_cfg, err, sizeof err) != 0) abort();
    g_ready = 1;
  }
  dmc_fw_command cmd;
  uint8_t joint;
  if (dmc_fw_decode_command(data, size, &cmd, &joint) == DMC_FW_RX_OK) {
    if (size != DMC_FW_COMMAND_FRAME_SIZE) abort();
    uint8_t again[DMC_FW_COMMAND_FRAME_SIZE];
    if (dmc_fw_encode_command(&cmd, joint, again, sizeof again) != sizeof again) abort();
    for (size_t i = 0; i < sizeof again; ++i)
      if (again[i] != data[i]) abort(); /* decode/encode round trip is exact */
  }
  dmc_fw_state_frame st;
  if (dmc_fw_decode_state(data, size, &st) == DMC_FW_RX_OK && size != DMC_FW_STATE_FRAME_SIZE) abort();

  dmc_fw_state s;
  dmc_fw_init(&s, &g_cfg, 0, 0);
  /* Feed the input as a stream of frames (so sequence handling is exercised too). */
  for (size_t off = 0; off < size; off += DMC_FW_COMMAND_FRAME_SIZE) {
    const size_t n = size - off < DMC_FW_COMMAND_FRAME_SIZE ? size - off : DMC_FW_COMMAND_FRAME_SIZE;
    if (dmc_fw_receive(&s, &g_cfg, data + off, n) == DMC_FW_RX_OK) {
      const dmc_fw_command* k = &s.cmd;
      if (k->mode >= DMC_FW_MODE_COUNT || k->kp_q16 < 0 || k->kp_q16 > g_cfg.kp_max_q16 || k->kd_q16 < 0 ||
          k->kd_q16 > g_cfg.kd_max_q16 || k->q_ref_q24 < g_cfg.q_min_q24 || k->q_ref_q24 > g_cfg.q_max_q24 ||
          k->tau_ref_q16 > g_cfg.torque_max_q16 || k->tau_ref_q16 < -g_cfg.torque_max_q16)
        abort();
    }
  }
  return 0;
}
