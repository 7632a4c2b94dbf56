/* libFuzzer target: arbitrary bytes into the command and state decoders and into dmc_fw_receive, and the
 * controller ticked after every accepted frame.
 * Invariants: no crash or UB (ASan/UBSan); decoders accept only well-formed frames and round-trip them
 * exactly; an accepted command leaves every reference (mode, q_ref, dq_ref, tau_ref, gains) inside the
 * configured limits; and whatever the command, the ticks that follow it keep the duty within +-duty_max and
 * the current reference within +-current_max, stay in the commanded mode, and raise no fault (the inputs
 * are a healthy joint at rest: a fault there could only come from the command). */
#include <stdint.h>
#include <stdlib.h>

#include "dmc_fw/config_host.h"
#include "dmc_fw/protocol.h"

#define TICKS_PER_FRAME 40 /* past the 16-tick supervision period, so bus voltage and I^2 t run too */

static dmc_fw_config g_cfg;
static int g_ready;

static void setup(void) {
  dmc_fw_physical_config p;
  dmc_fw_physical_defaults(&p);
  p.adc_calibration_s = 1.0 / p.tick_rate_hz; /* one tick: the fuzzer's frames act at once */
  char err[128];
  if (dmc_fw_config_from_physical(&p, &g_cfg, err, sizeof err) != 0) abort();
  g_ready = 1;
}

static void check_decoders(const uint8_t* data, size_t size) {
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
}

static void check_command(const dmc_fw_command* k) {
  const dmc_fw_config* c = &g_cfg;
  if (k->mode >= DMC_FW_MODE_COUNT || k->kp_q16 < 0 || k->kp_q16 > c->kp_max_q16 || k->kd_q16 < 0 ||
      k->kd_q16 > c->kd_max_q16 || k->q_ref_q24 < c->q_min_q24 || k->q_ref_q24 > c->q_max_q24 ||
      k->dq_ref_q16 > c->dq_max_q16 || k->dq_ref_q16 < -c->dq_max_q16 || k->tau_ref_q16 > c->torque_max_q16 ||
      k->tau_ref_q16 < -c->torque_max_q16 || (k->flags & (uint8_t)~DMC_FW_FLAGS_KNOWN) != 0u)
    abort();
}

/* Ticks a healthy joint at rest (current ADC at its offset with a little noise, 80 V bus, encoder jitter of
 * a few counts) under the command in force; the input bytes pick the noise. */
static void run_ticks(dmc_fw_state* s, uint16_t* encoder, const uint8_t* noise, size_t n) {
  const dmc_fw_config* c = &g_cfg;
  for (int t = 0; t < TICKS_PER_FRAME; ++t) {
    const uint8_t b = n ? noise[(size_t)t % n] : 0u;
    *encoder = (uint16_t)(*encoder + (b % 7u) - 3u);
    const dmc_fw_inputs in = {(uint16_t)(c->adc_offset_nominal + (int32_t)(b % 16u) - 8), 3277u, *encoder};
    dmc_fw_outputs out;
    dmc_fw_tick(s, c, &in, &out);
    if (out.duty_q15 > c->duty_max_q15 || out.duty_q15 < -c->duty_max_q15) abort();
    if (out.i_ref_q16 > c->current_max_q16 || out.i_ref_q16 < -c->current_max_q16) abort();
    if (out.faults != 0u || out.mode != s->cmd.mode) abort();
  }
}

int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (!g_ready) setup();
  check_decoders(data, size);

  dmc_fw_state s;
  uint16_t encoder = 0;
  dmc_fw_init(&s, &g_cfg, encoder, 0);
  run_ticks(&s, &encoder, data, 0); /* the one-tick ADC calibration; OFF stays OFF */
  /* Feed the input as a stream of frames (so sequence handling is exercised too). */
  for (size_t off = 0; off < size; off += DMC_FW_COMMAND_FRAME_SIZE) {
    const size_t n = size - off < DMC_FW_COMMAND_FRAME_SIZE ? size - off : DMC_FW_COMMAND_FRAME_SIZE;
    if (dmc_fw_receive(&s, &g_cfg, data + off, n) == DMC_FW_RX_OK) {
      check_command(&s.cmd);
      run_ticks(&s, &encoder, data + off, n);
    }
  }
  return 0;
}
