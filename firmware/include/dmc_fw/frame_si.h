/* Host side: the fixed-point fields of the firmware's frames and outputs in SI units. The one place that
 * knows each field's Q format (protocol.h documents the formats), so no caller divides by 2^16 itself.
 * Floating point: never compiled into the target. */
#ifndef DMC_FW_FRAME_SI_H
#define DMC_FW_FRAME_SI_H

#include <stdint.h>

#include "joint_controller.h"
#include "protocol.h"

#ifdef __cplusplus
extern "C" {
#endif

#define DMC_FW_Q24_ONE 16777216.0
#define DMC_FW_Q16_ONE 65536.0
#define DMC_FW_Q15_ONE 32768.0

/* A state frame's measurements in SI. */
typedef struct {
  double q;       /* rad, joint angle (Q8.24) */
  double dq;      /* rad/s (Q16.16) */
  double current; /* A, measured q-axis current (Q16.16) */
  double tau;     /* Nm, Kt r i from the measured current (Q16.16) */
} dmc_fw_state_si;

static inline double dmc_fw_q24_to_si(int32_t v) { return (double)v / DMC_FW_Q24_ONE; }
static inline double dmc_fw_q16_to_si(int32_t v) { return (double)v / DMC_FW_Q16_ONE; }
/* Signed PWM duty as a fraction of the bus voltage (Q1.15). */
/* The co-simulation calls this at 40 kHz per joint: a multiplication by the (exact) power of two, not a division. */
static inline double dmc_fw_duty_to_si(int16_t duty_q15) { return (double)duty_q15 * (1.0 / DMC_FW_Q15_ONE); }

static inline dmc_fw_state_si dmc_fw_state_to_si(const dmc_fw_state_frame* st) {
  dmc_fw_state_si s;
  s.q = dmc_fw_q24_to_si(st->q_q24);
  s.dq = dmc_fw_q16_to_si(st->dq_q16);
  s.current = dmc_fw_q16_to_si(st->i_q16);
  s.tau = dmc_fw_q16_to_si(st->tau_q16);
  return s;
}

#ifdef __cplusplus
}
#endif

#endif /* DMC_FW_FRAME_SI_H */
