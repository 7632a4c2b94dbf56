/* Joint controller tick, command handling and safety (interface: joint_controller.h, formats: fixed.h).
 *
 * Design decisions:
 * - References arrive at 500 Hz, 80 ticks apart. Between frames the position reference is EXTRAPOLATED
 *   with the commanded velocity (q_ref + dq_ref * t, for at most extrapolation_ticks), the velocity and
 *   torque references are held. Interpolating between two frames would need the next frame and so add a
 *   whole frame (2 ms) of latency; dq_ref is d/dt q_ref by construction in the whole-body layer, so the
 *   first-order hold tracks a smooth plan without that delay and without steps every 2 ms.
 * - Current-PI anti-windup by CLAMPING (conditional integration): the integrator stops when the voltage
 *   is saturated and the error would drive it further into saturation, and is bounded by the voltage
 *   limit. Unlike back-calculation it needs no extra gain, and in fixed point it cannot overshoot its own
 *   bound; the R*i and back-EMF feed-forward terms carry most of the voltage anyway.
 * - Bumpless transfer: on a change between current-controlled modes the jump in the current reference is
 *   captured and removed linearly over blend_ticks; the PI integrator is kept. Not on a fault's fallback:
 *   that acts on the tripping tick, integrator cleared (a blend would keep driving the tripped current).
 * - Division appears only as 32-bit hardware division (Cortex-M3/M4 SDIV) and rounds toward zero.
 */
#include "dmc_fw/joint_controller.h"

#include <string.h>

#include "dmc_fw/fixed.h"
#include "dmc_fw/protocol.h"

static void inc16(uint16_t* x) {
  if (*x != 0xFFFFu) ++*x;
}

/* ---- configuration check: one numbered reason per check (dmc_fw_config_error), in groups ----------- */

/* Sensor scales bound every measured signal by construction (so the tick needs no saturation there):
 * |i| < 65535 * 0.25 A, V_bus < 65535 * 0.25 V, |raw velocity| < 16384 * 2^31 / 2^32 rad/s < 2^29 Q16. */
static dmc_fw_config_error check_sensing(const dmc_fw_config* c) {
  if (c->tick_rate_hz <= 0) return DMC_FW_CONFIG_TICK_RATE;
  if (c->adc_max <= 0) return DMC_FW_CONFIG_ADC_MAX;
  if (c->adc_max > 65535) return DMC_FW_CONFIG_ADC_MAX_16_BIT; /* the rail test compares a 16-bit reading */
  /* The offset inside the ADC range keeps |adc - offset| < 2^16 (the current's bound below) and the
   * calibration's deviation inside int32; a negative tolerance would fault every calibration. */
  if (c->adc_offset_nominal <= 0 || c->adc_offset_nominal >= c->adc_max) return DMC_FW_CONFIG_ADC_OFFSET_NOMINAL;
  if (c->adc_offset_tolerance < 0) return DMC_FW_CONFIG_ADC_OFFSET_TOLERANCE;
  if (c->adc_calibration_ticks < 0 || c->adc_calibration_ticks > 65535) return DMC_FW_CONFIG_ADC_CALIBRATION_TICKS;
  if (c->rad_per_count_q48 <= 0) return DMC_FW_CONFIG_RAD_PER_COUNT;
  if (c->vel_per_count_q32 <= 0) return DMC_FW_CONFIG_VEL_PER_COUNT;
  if (c->encoder_max_step <= 0 || c->encoder_max_step >= 16384) return DMC_FW_CONFIG_ENCODER_MAX_STEP;
  if (c->amp_per_count_q24 <= 0 || c->amp_per_count_q24 >= (1 << 22)) return DMC_FW_CONFIG_AMP_PER_COUNT;
  if (c->volt_per_count_q24 <= 0 || c->volt_per_count_q24 >= (1 << 22)) return DMC_FW_CONFIG_VOLT_PER_COUNT;
  if (c->vel_alpha_q30 <= 0 || c->vel_alpha_q30 > DMC_FW_ONE_Q30) return DMC_FW_CONFIG_VEL_ALPHA;
  return DMC_FW_CONFIG_OK;
}

static dmc_fw_config_error check_motor_and_current_loop(const dmc_fw_config* c) {
  if (c->inv_kt_r_q16 <= 0) return DMC_FW_CONFIG_INV_KT_R;
  if (c->kt_r_q16 <= 0) return DMC_FW_CONFIG_KT_R;
  if (c->ke_r_q16 < 0) return DMC_FW_CONFIG_KE_R;
  if (c->resistance_q16 < 0) return DMC_FW_CONFIG_RESISTANCE;
  if (c->pi_kp_q16 < 0) return DMC_FW_CONFIG_PI_KP;
  if (c->pi_ki_q16 < 0) return DMC_FW_CONFIG_PI_KI;
  if (c->duty_max_q15 <= 0 || c->duty_max_q15 > 32767) return DMC_FW_CONFIG_DUTY_MAX;
  return DMC_FW_CONFIG_OK;
}

static dmc_fw_config_error check_limits(const dmc_fw_config* c) {
  if (c->current_max_q16 <= 0 || c->current_max_q16 > (int32_t)(8000 * 65536)) return DMC_FW_CONFIG_CURRENT_MAX;
  if (c->current_continuous_q16 <= 0 || c->current_continuous_q16 > c->current_max_q16)
    return DMC_FW_CONFIG_CURRENT_CONTINUOUS;
  if (c->current_trip_q16 < c->current_max_q16) return DMC_FW_CONFIG_CURRENT_TRIP;
  /* Until the offset is calibrated the current reads with the nominal one: an offset at the edge of its
   * tolerance must still read below the trip, so that an over-current then means a real current. */
  if (dmc_fw_round_shift((int64_t)c->adc_offset_tolerance * c->amp_per_count_q24, 8) >= c->current_trip_q16)
    return DMC_FW_CONFIG_OFFSET_TOLERANCE_TRIP;
  if (c->i2_continuous_q16 != dmc_fw_round_shift((int64_t)c->current_continuous_q16 * c->current_continuous_q16, 16))
    return DMC_FW_CONFIG_I2_CONTINUOUS;
  if (c->torque_max_q16 <= 0) return DMC_FW_CONFIG_TORQUE_MAX;
  if (c->q_min_q24 >= c->q_max_q24) return DMC_FW_CONFIG_Q_ORDER;
  if (c->q_min_q24 < -(64 << 24) || c->q_max_q24 > (64 << 24)) return DMC_FW_CONFIG_Q_RANGE;
  if (c->q_margin_q24 < 0 || c->q_margin_q24 > (16 << 24)) return DMC_FW_CONFIG_Q_MARGIN;
  if (c->dq_max_q16 <= 0 || c->dq_max_q16 >= (1 << 24)) return DMC_FW_CONFIG_DQ_MAX;
  if (c->kp_max_q16 < 0) return DMC_FW_CONFIG_KP_MAX;
  if (c->kd_max_q16 < 0) return DMC_FW_CONFIG_KD_MAX;
  if (c->damp_kd_q16 < 0) return DMC_FW_CONFIG_DAMP_KD;
  /* Bus voltage bounds keep v * 256 inside int32 for the duty division. */
  if (c->vbus_min_q16 <= 0) return DMC_FW_CONFIG_VBUS_MIN;
  if (c->vbus_max_q16 <= c->vbus_min_q16 || c->vbus_max_q16 > (int32_t)(120 * 65536)) return DMC_FW_CONFIG_VBUS_MAX;
  if (c->i2t_limit_q16 <= 0) return DMC_FW_CONFIG_I2T_LIMIT;
  if (c->i2t_trip_q16 < c->i2t_limit_q16 || c->i2t_trip_q16 > ((int64_t)1 << 60)) return DMC_FW_CONFIG_I2T_TRIP;
  return DMC_FW_CONFIG_OK;
}

static dmc_fw_config_error check_friction_compensation(const dmc_fw_config* c) {
  if (c->fc_coulomb_q16 < 0) return DMC_FW_CONFIG_FC_COULOMB;
  if (c->fc_viscous_q16 < 0) return DMC_FW_CONFIG_FC_VISCOUS;
  if (c->fc_inv_band_q16 < 0) return DMC_FW_CONFIG_FC_INV_BAND;
  if (c->fc_max_q16 < 0 || c->fc_max_q16 > c->current_max_q16) return DMC_FW_CONFIG_FC_MAX;
  return DMC_FW_CONFIG_OK;
}

static dmc_fw_config_error check_timing(const dmc_fw_config* c) {
  /* The per-tick reference step dq_max * dt must fit Q40 in int32 (78 rad/s at 40 kHz), and
   * extrapolation_ticks < 2^12 keeps step * t inside int64. */
  if (c->inv_tick_rate_q32 <= 0 || c->inv_tick_rate_q32 >= (1 << 24)) return DMC_FW_CONFIG_INV_TICK_RATE;
  if ((int64_t)c->dq_max_q16 * c->inv_tick_rate_q32 >= ((int64_t)1 << 39)) return DMC_FW_CONFIG_REFERENCE_STEP;
  if (c->extrapolation_ticks >= 4096u) return DMC_FW_CONFIG_EXTRAPOLATION_TICKS;
  if (c->blend_ticks > 32767u) return DMC_FW_CONFIG_BLEND_TICKS;
  if (c->overcurrent_ticks == 0) return DMC_FW_CONFIG_OVERCURRENT_TICKS;
  if (c->adc_saturation_ticks == 0) return DMC_FW_CONFIG_ADC_SATURATION_TICKS;
  if (c->watchdog_ticks == 0) return DMC_FW_CONFIG_WATCHDOG_TICKS;
  /* The watchdog counter stops one past the limit: at UINT32_MAX it would wrap and never fire. */
  if (c->watchdog_ticks > 0x80000000u) return DMC_FW_CONFIG_WATCHDOG_TICKS_MAX;
  return DMC_FW_CONFIG_OK;
}

dmc_fw_config_error dmc_fw_config_check(const dmc_fw_config* c) {
  if (c == NULL) return DMC_FW_CONFIG_NULL;
  if (c->magic != DMC_FW_CONFIG_MAGIC) return DMC_FW_CONFIG_MAGIC_MISMATCH;
  dmc_fw_config_error e = check_sensing(c);
  if (e == DMC_FW_CONFIG_OK) e = check_motor_and_current_loop(c);
  if (e == DMC_FW_CONFIG_OK) e = check_limits(c);
  if (e == DMC_FW_CONFIG_OK) e = check_friction_compensation(c);
  if (e == DMC_FW_CONFIG_OK) e = check_timing(c);
  return e;
}

void dmc_fw_init(dmc_fw_state* s, const dmc_fw_config* c, uint16_t encoder, int32_t q_init_q24) {
  memset(s, 0, sizeof *s);
  s->enc_last = encoder;
  s->q0_q24 = q_init_q24;
  s->q_q24 = q_init_q24;
  s->cmd.mode = DMC_FW_MODE_OFF;
  s->cmd.q_ref_q24 = q_init_q24;
  s->mode = DMC_FW_MODE_OFF;
  s->config_error = (uint8_t)dmc_fw_config_check(c);
  if (s->config_error != DMC_FW_CONFIG_OK) {
    s->faults = DMC_FW_FAULT_CONFIG;
    return;
  }
  s->adc_offset = c->adc_offset_nominal;
  s->calibration_left = (uint16_t)c->adc_calibration_ticks;
}

/* The I^2 t estimate bounded to [0, 2 trip], its trip fault and the derating it implies (supervise() and
 * re-homing). */
static void set_i2t(dmc_fw_state* s, const dmc_fw_config* c, int64_t acc) {
  if (acc < 0) acc = 0;
  if (acc > 2 * c->i2t_trip_q16) acc = 2 * c->i2t_trip_q16;
  s->i2t_q16 = acc;
  if (acc > c->i2t_trip_q16) s->faults |= DMC_FW_FAULT_THERMAL;
  s->derate = acc > c->i2t_limit_q16;
}

void dmc_fw_rehome(dmc_fw_state* s, const dmc_fw_config* c, uint16_t encoder, int32_t q_init_q24) {
  const int64_t i2t = s->i2t_q16;
  const dmc_fw_rx_stats rx = s->rx;
  const uint32_t tick = s->tick;
  dmc_fw_init(s, c, encoder, q_init_q24);
  s->rx = rx;
  s->tick = tick;
  if (s->faults & DMC_FW_FAULT_CONFIG) { /* the joint stays shorted; the estimate waits for a good config */
    s->i2t_q16 = i2t < 0 ? 0 : i2t;
    return;
  }
  set_i2t(s, c, i2t); /* bounded to this (possibly new) configuration's range */
}

void dmc_fw_clear_faults(dmc_fw_state* s) {
  s->faults &= DMC_FW_PERMANENT_FAULTS; /* a wrong angle or offset stays a fault until re-initialized */
  s->overcurrent_count = 0;
  s->adc_rail_count = 0;
}

/* ---- sensing ---------------------------------------------------------------------------------------- */

/* Bus voltage and the voltage limit derived from it. The voltage used for control is bounded by vbus_max
 * (<= 120 V): an over-reading ADC raises the overvoltage fault, and the bound keeps v * 256 inside int32
 * in the duty division. */
static void sample_vbus(dmc_fw_state* s, const dmc_fw_config* c, uint16_t adc_vbus) {
  s->vbus_q16 = (int32_t)dmc_fw_round_shift((int64_t)adc_vbus * c->volt_per_count_q24, 8);
  s->vbus_ctl_q16 = s->vbus_q16 > c->vbus_max_q16 ? c->vbus_max_q16 : s->vbus_q16;
  s->v_max_q16 = (int32_t)dmc_fw_round_shift((int64_t)s->vbus_ctl_q16 * c->duty_max_q15, 15);
  s->duty_den = (uint16_t)(s->vbus_ctl_q16 > 0 ? s->vbus_ctl_q16 >> 7 : 0);
}

static void sense(dmc_fw_state* s, const dmc_fw_config* c, const dmc_fw_inputs* in, bool* arith) {
  /* Encoder: signed 16-bit difference handles the counter wrap; multi-turn position is accumulated. */
  const uint16_t d = (uint16_t)(in->encoder - s->enc_last);
  s->enc_last = in->encoder;
  int32_t step = d >= 0x8000u ? (int32_t)d - 0x10000 : (int32_t)d;
  if ((uint32_t)(step + c->encoder_max_step) > 2u * (uint32_t)c->encoder_max_step) { /* |step| > max */
    s->faults |= DMC_FW_FAULT_ENCODER_JUMP;
    step = step > 0 ? c->encoder_max_step : -c->encoder_max_step; /* keeps the velocity bounded */
  }
  /* |step| <= encoder_max_step < 2^14: a 32-bit range test replaces a 64-bit saturation. */
  if (s->enc_count > INT32_MAX - 16384 || s->enc_count < INT32_MIN + 16384) *arith = true;
  else s->enc_count += step;
  const int64_t moved = dmc_fw_round_shift((int64_t)s->enc_count * c->rad_per_count_q48, 24);
  s->q_q24 = dmc_fw_sat32((int64_t)s->q0_q24 + moved, arith);
  /* Velocity: the encoder step times the velocity of one count per tick, then a first-order low-pass.
   * |raw| < 2^29 (config check) and the filter output stays within its inputs' range: no saturation. */
  const int32_t raw = (int32_t)dmc_fw_round_shift((int64_t)step * c->vel_per_count_q32, 16);
  const int32_t err = raw - s->dq_q16;
  s->dq_q16 += (int32_t)dmc_fw_round_shift((int64_t)err * c->vel_alpha_q30, 30);

  /* Current: offset calibrated while the bridge is off at start-up. */
  const int32_t adc = in->adc_current;
  if (s->calibration_left != 0u) {
    s->adc_sum += (uint32_t)adc; /* <= 65535 ticks * 65535 counts: fits uint32 */
    if (--s->calibration_left == 0u) {
      const uint32_t n = (uint32_t)c->adc_calibration_ticks;
      s->adc_offset = (int32_t)((s->adc_sum + n / 2u) / n);
      const int32_t dev = s->adc_offset - c->adc_offset_nominal;
      if (dev > c->adc_offset_tolerance || dev < -c->adc_offset_tolerance) s->faults |= DMC_FW_FAULT_CALIBRATION;
    }
  }
  if ((uint32_t)(adc - 1) >= (uint32_t)(c->adc_max - 1)) { /* adc <= 0 or adc >= adc_max, one compare */
    inc16(&s->adc_rail_count);
    if (s->adc_rail_count >= c->adc_saturation_ticks) s->faults |= DMC_FW_FAULT_ADC_SATURATION;
  } else {
    s->adc_rail_count = 0;
  }
  /* Bounded by the config check: |adc - offset| < 2^16 counts times < 2^22 (Q24) -> < 2^30 in Q16. */
  s->i_q16 = (int32_t)dmc_fw_round_shift((int64_t)(adc - s->adc_offset) * c->amp_per_count_q24, 8);
  /* The bus voltage moves slowly: sampled in the 2.5 kHz supervision slot, and on every tick while the
   * offset is calibrated, so that it is valid before the bridge is first enabled. */
  if (s->calibration_left != 0u) sample_vbus(s, c, in->adc_vbus);
}

/* Gear-friction feed-forward in Q16 A (see dmc_fw_config), for the supervision slot. It pushes the way the
 * joint already moves, so an impact backdrives the gear against the Coulomb + viscous loss it would
 * otherwise meet. */
static void update_friction_compensation(dmc_fw_state* s, const dmc_fw_config* c) {
  /* dq / band in Q16, saturated to +-1 (|dq| < 2^29, |inv_band| < 2^31: the product fits int64). */
  int64_t x = dmc_fw_round_shift((int64_t)s->dq_q16 * c->fc_inv_band_q16, 16);
  if (x > 65536) x = 65536;
  if (x < -65536) x = -65536;
  const int64_t i = dmc_fw_round_shift(x * c->fc_coulomb_q16, 16) + dmc_fw_round_shift((int64_t)s->dq_q16 * c->fc_viscous_q16, 16);
  s->fc_clamped = (uint8_t)(i > c->fc_max_q16 || i < -(int64_t)c->fc_max_q16);
  s->fc_i_q16 = s->fc_clamped ? (i > 0 ? c->fc_max_q16 : -c->fc_max_q16) : (int32_t)i;
}

/* The slow supervision slot, every 16th tick (2.5 kHz at 40 kHz, i.e. at most 0.4 ms late): bus voltage
 * (the bridge's own comparators act within a PWM period), I^2 t in A^2 ticks above the continuous
 * rating, bounded at 0 and at twice the trip level (heating has time constants of seconds, so the
 * increment is scaled by 16: the same A^2 s budget at a sixteenth of the cost), and the friction
 * feed-forward (see dmc_fw_config). */
static void supervise(dmc_fw_state* s, const dmc_fw_config* c, const dmc_fw_inputs* in) {
  sample_vbus(s, c, in->adc_vbus);
  if (s->calibration_left == 0u) {
    if (s->vbus_q16 < c->vbus_min_q16) s->faults |= DMC_FW_FAULT_UNDERVOLTAGE;
    if (s->vbus_q16 > c->vbus_max_q16) s->faults |= DMC_FW_FAULT_OVERVOLTAGE;
  }
  const int64_t i2 = dmc_fw_round_shift((int64_t)s->i_q16 * s->i_q16, 16);
  set_i2t(s, c, s->i2t_q16 + (i2 - c->i2_continuous_q16) * 16);
  update_friction_compensation(s, c);
}

/* Every tick: over-current and the watchdog. `calibrating`: this tick's current sample went into the
 * offset's average (read before sense() counted the calibration down). */
static void protect(dmc_fw_state* s, const dmc_fw_config* c, bool calibrating) {
  const uint32_t trip = (uint32_t)c->current_trip_q16; /* > 0 (config check) */
  if ((uint32_t)s->i_q16 + trip > 2u * trip) {          /* |i| > trip in one compare */
    inc16(&s->overcurrent_count);
    /* While the offset is calibrated the bridge is off: a current above the trip (which an offset inside
     * its tolerance cannot fake, config check) flows through the diodes of a back-driven motor, and the
     * offset averaged over it is wrong. A run that had such a sample, whenever it trips, latches the
     * permanent calibration fault too, so that clearing the faults cannot bring that offset into use. */
    s->overcurrent_calibrating |= (uint8_t)calibrating;
    if (s->overcurrent_count >= c->overcurrent_ticks)
      s->faults |= s->overcurrent_calibrating ? (DMC_FW_FAULT_OVERCURRENT | DMC_FW_FAULT_CALIBRATION) : DMC_FW_FAULT_OVERCURRENT;
  } else {
    s->overcurrent_count = 0;
    s->overcurrent_calibrating = 0;
  }
  /* Watchdog: the counter stops one past the limit; only an active command arms it. */
  if (s->ticks_since_cmd <= c->watchdog_ticks) ++s->ticks_since_cmd;
  if (s->ticks_since_cmd > c->watchdog_ticks && s->have_cmd && s->cmd.mode != DMC_FW_MODE_OFF)
    s->faults |= DMC_FW_FAULT_WATCHDOG;
}

/* ---- control ---------------------------------------------------------------------------------------- */

/* The commanded mode, or under a fault its fallback, in this order (joint_controller.h): a commanded OFF
 * stays; a sensor fault shorts the windings (DAMP needs the current and the velocity); a current fault
 * damps (only the current loop bounds the current: shorted windings carry the back-EMF's, uncontrolled);
 * a commanded BRAKE stays, over-voltage shorts the windings (DAMP would regenerate into the bus); any other
 * fault damps. */
static uint8_t mode_in_force(const dmc_fw_state* s) {
  if (s->calibration_left != 0u) return DMC_FW_MODE_OFF;
  const uint16_t f = s->faults;
  if (f == 0u) return s->cmd.mode;
  if (s->cmd.mode == DMC_FW_MODE_OFF) return DMC_FW_MODE_OFF;
  if (f & DMC_FW_SENSOR_FAULTS) return DMC_FW_MODE_BRAKE;
  if (f & DMC_FW_CURRENT_FAULTS) return DMC_FW_MODE_DAMP;
  return (s->cmd.mode == DMC_FW_MODE_BRAKE || (f & DMC_FW_FAULT_OVERVOLTAGE)) ? DMC_FW_MODE_BRAKE : DMC_FW_MODE_DAMP;
}

/* DAMP, POSITION and CURRENT_TORQUE control the winding current (the PI loop runs); OFF and BRAKE do not. */
static bool current_controlled(uint8_t mode) {
  const uint32_t modes = (1u << DMC_FW_MODE_DAMP) | (1u << DMC_FW_MODE_POSITION) | (1u << DMC_FW_MODE_CURRENT_TORQUE);
  return ((modes >> mode) & 1u) != 0u; /* mode < DMC_FW_MODE_COUNT: validated on receipt */
}

/* ---- the reference of each mode (moteus: ISR_Do<Mode>) ------------------------------------------------ */

/* POSITION and CURRENT_TORQUE (torque = true): the joint law, current reference in Q16 A before the
 * current limit. Called with a constant `torque`, so each mode gets its own inlined copy. */
static inline int32_t joint_law(dmc_fw_state* s, const dmc_fw_config* c, bool torque, uint16_t* limits,
                                bool* arith) {
  const dmc_fw_command* k = &s->cmd;
  *limits |= s->cmd_limits; /* the clamps applied to the command in force */
  /* First-order hold of the position reference (see the design note at the top). */
  const uint32_t t = s->ticks_since_cmd < c->extrapolation_ticks ? s->ticks_since_cmd : c->extrapolation_ticks;
  /* |q_ref| <= 64 rad (config check) and |ext| < 2^27 (8 rad): the sum fits int32. */
  const int32_t ext = (int32_t)dmc_fw_round_shift((int64_t)s->q_step_q40 * (int32_t)t, 16);
  const int32_t q_ext = k->q_ref_q24 + ext;
  /* At or beyond a limit the reference stops there, and so does its velocity: an outward dq_ref left in
   * the D term would hold the joint kd dq_ref / kp past the limit. */
  int32_t q_ref = q_ext, dq_ref = k->dq_ref_q16;
  if (q_ext >= c->q_max_q24) {
    q_ref = c->q_max_q24;
    if (q_ext > c->q_max_q24 || dq_ref > 0) *limits |= DMC_FW_LIMIT_POSITION;
    if (dq_ref > 0) dq_ref = 0;
  } else if (q_ext <= c->q_min_q24) {
    q_ref = c->q_min_q24;
    if (q_ext < c->q_min_q24 || dq_ref < 0) *limits |= DMC_FW_LIMIT_POSITION;
    if (dq_ref < 0) dq_ref = 0;
  }
  /* Errors saturated to int32: every gain product is one 32x32 -> 64 multiply, below 2^62. */
  const int32_t e_q = dmc_fw_sat32((int64_t)q_ref - s->q_q24, arith);
  const int32_t e_dq = dq_ref - s->dq_q16; /* |dq_ref| < 2^24, |dq| < 2^29 */
  /* Q32 products summed, rounded once to Q16 (P * e_q is Q40: brought to Q32 first). */
  int64_t i32 = dmc_fw_round_shift((int64_t)k->kp_q16 * e_q, 8) + (int64_t)k->kd_q16 * e_dq;
  if (torque) {
    i32 += (int64_t)k->tau_ref_q16 * c->inv_kt_r_q16;
    if (k->flags & DMC_FW_FLAG_FRICTION_COMP) {
      i32 += (int64_t)s->fc_i_q16 * 65536;
      if (s->fc_clamped) *limits |= DMC_FW_LIMIT_FRICTION_COMP;
    }
  }
  return dmc_fw_sat32(dmc_fw_round_shift(i32, 16), arith);
}

/* CURRENT_TORQUE: i_ref = tau_ref / (Kt r) + P (q_ref - q) + D (dq_ref - dq) [+ friction feed-forward]. */
static inline int32_t reference_current_torque(dmc_fw_state* s, const dmc_fw_config* c, uint16_t* limits,
                                               bool* arith) {
  return joint_law(s, c, true, limits, arith);
}

/* POSITION: i_ref = P (q_ref - q) + D (dq_ref - dq). */
static inline int32_t reference_position(dmc_fw_state* s, const dmc_fw_config* c, uint16_t* limits, bool* arith) {
  return joint_law(s, c, false, limits, arith);
}

/* DAMP: i_ref = -D_damp dq, Q16 A. */
static inline int32_t reference_damp(const dmc_fw_state* s, const dmc_fw_config* c, bool* arith) {
  return dmc_fw_sat32(dmc_fw_round_shift(-(int64_t)c->damp_kd_q16 * s->dq_q16, 16), arith);
}

/* ---- the stages after the reference ------------------------------------------------------------------ */

/* A change of the mode in force: between current-controlled modes the step in i_ref is captured for the
 * bumpless blend; leaving current control clears the integrator. */
static void change_mode(dmc_fw_state* s, const dmc_fw_config* c, uint8_t mode, int32_t i_ref, bool* arith) {
  if (current_controlled(mode) && current_controlled(s->mode) && c->blend_ticks > 0u) {
    s->blend_offset_q16 = dmc_fw_sat32((int64_t)s->i_ref_q16 - i_ref, arith);
    s->blend_left = (uint16_t)c->blend_ticks;
  } else {
    s->blend_left = 0;
    s->blend_offset_q16 = 0;
  }
  if (!current_controlled(mode)) s->integ_q16 = 0;
  s->mode = mode;
}

/* One tick of the bumpless blend: offset * left / blend_ticks, decaying to 0 at the end, in 32-bit
 * arithmetic (blend_ticks <= 32767 keeps rem * left below 2^30). */
static int32_t blend_step(dmc_fw_state* s, const dmc_fw_config* c, int32_t i_ref, bool* arith) {
  const int32_t step = s->blend_offset_q16 / (int32_t)c->blend_ticks;
  const int32_t rem = s->blend_offset_q16 - step * (int32_t)c->blend_ticks;
  const int32_t off = step * (int32_t)s->blend_left + (rem * (int32_t)s->blend_left) / (int32_t)c->blend_ticks;
  --s->blend_left;
  return dmc_fw_add(i_ref, off, arith);
}

/* A mode forced by a fault acts at once: a blend would keep driving the current that may have tripped
 * (or, in progress, finish the commanded change), and the integrator holds the old mode's voltage. */
static void cut_to_mode(dmc_fw_state* s, uint8_t mode) {
  s->blend_left = 0;
  s->blend_offset_q16 = 0;
  s->integ_q16 = 0;
  s->mode = mode;
}

/* Bumpless transfer (see the design note at the top): the mode change, then the blend while it lasts;
 * under a fault (`forced`: the faults selected the mode) no blend at all. */
static inline int32_t bumpless_transfer(dmc_fw_state* s, const dmc_fw_config* c, uint8_t mode, bool forced,
                                        int32_t i_ref, bool* arith) {
  if (forced) {
    if (mode != s->mode || s->blend_left != 0u) cut_to_mode(s, mode);
    return i_ref;
  }
  if (mode != s->mode) change_mode(s, c, mode, i_ref, arith);
  if (s->blend_left != 0u) i_ref = blend_step(s, c, i_ref, arith);
  return i_ref;
}

/* The current limit: the peak rating, derated to the continuous one by I^2 t. */
static int32_t limit_current(const dmc_fw_config* c, int32_t i_ref, bool derate, uint16_t* limits) {
  int32_t i_lim = c->current_max_q16;
  if (derate) {
    i_lim = c->current_continuous_q16;
    *limits |= DMC_FW_LIMIT_THERMAL;
  }
  bool hit = false;
  i_ref = dmc_fw_clamp(i_ref, -i_lim, i_lim, &hit);
  if (hit) *limits |= DMC_FW_LIMIT_CURRENT;
  return i_ref;
}

/* Current PI towards s->i_ref_q16 with R i_ref and back-EMF feed-forward; the voltage in Q16 V, bounded by
 * v_max, with anti-windup by clamping (see the design note at the top). */
static int32_t current_pi(dmc_fw_state* s, const dmc_fw_config* c, uint16_t* limits) {
  const int32_t v_max = s->v_max_q16;
  const int32_t e = s->i_ref_q16 - s->i_q16; /* |i_ref| <= 8000 A, |i| < 16384 A: inside int32 */
  /* R i_ref + Ke r dq + Kp e: Q32 products summed, rounded once. */
  const int64_t v32 = (int64_t)c->resistance_q16 * s->i_ref_q16 + (int64_t)c->ke_r_q16 * s->dq_q16 +
                      (int64_t)c->pi_kp_q16 * e;
  const int64_t v_raw = dmc_fw_round_shift(v32, 16) + s->integ_q16;
  const int64_t di = dmc_fw_round_shift((int64_t)c->pi_ki_q16 * e, 16);
  /* Saturated, and the error pushes further into the saturation: the integrator holds. */
  int32_t v;
  bool hold = false;
  if (v_raw > v_max) {
    v = v_max;
    hold = di > 0;
    *limits |= DMC_FW_LIMIT_VOLTAGE;
  } else if (v_raw < -v_max) {
    v = -v_max;
    hold = di <= 0;
    *limits |= DMC_FW_LIMIT_VOLTAGE;
  } else {
    v = (int32_t)v_raw;
  }
  if (hold) {
    *limits |= DMC_FW_LIMIT_INTEGRATOR;
  } else {
    const int64_t integ = (int64_t)s->integ_q16 + di;
    if (integ > v_max || integ < -v_max) *limits |= DMC_FW_LIMIT_INTEGRATOR;
    s->integ_q16 = integ > v_max ? v_max : (integ < -v_max ? -v_max : (int32_t)integ);
  }
  return v;
}

/* duty = v / vbus in Q15: (v * 2^8) / (vbus >> 7); |v| <= 120 V keeps v * 256 inside int32. */
static int32_t duty_of(const dmc_fw_state* s, const dmc_fw_config* c, int32_t v) {
  const int32_t den = s->duty_den;
  const int32_t duty = den > 0 ? (v * 256) / den : 0;
  bool hit = false;
  return dmc_fw_clamp(duty, -c->duty_max_q15, c->duty_max_q15, &hit);
}

/* The current loop of the current-controlled modes: the limited reference through the PI to the duty
 * (Q15); OFF and BRAKE drive no current, so their loop state is cleared. */
static inline int32_t drive_current(dmc_fw_state* s, const dmc_fw_config* c, uint8_t mode, int32_t i_ref,
                                    uint16_t* limits) {
  if (!current_controlled(mode)) {
    s->i_ref_q16 = 0;
    s->integ_q16 = 0;
    s->v_q16 = 0;
    return 0;
  }
  s->i_ref_q16 = i_ref;
  s->v_q16 = current_pi(s, c, limits);
  return duty_of(s, c, s->v_q16);
}

/* The outputs of one tick, from the state the stages left. */
static inline void write_outputs(const dmc_fw_state* s, uint8_t mode, int32_t duty, dmc_fw_outputs* out) {
  out->duty_q15 = (int16_t)duty;
  out->pwm_enable = (uint8_t)(mode != DMC_FW_MODE_OFF);
  out->mode = mode;
  out->v_cmd_q16 = s->v_q16;
  out->i_ref_q16 = s->i_ref_q16;
  out->limits = s->limits;
  out->faults = s->faults;
}

/* A configuration fault: nothing can be trusted, so the windings are shorted. */
static void hold_config_fault(dmc_fw_state* s, dmc_fw_outputs* out) {
  s->mode = DMC_FW_MODE_BRAKE;
  s->i_ref_q16 = s->v_q16 = s->integ_q16 = 0;
  out->duty_q15 = 0;
  out->pwm_enable = 1;
  out->mode = s->mode;
  out->v_cmd_q16 = 0;
  out->i_ref_q16 = 0;
  out->limits = s->limits = 0;
  out->faults = s->faults;
}

/* One tick: sense, supervise (every 16th tick), protect, the mode's reference, bumpless transfer, current
 * limit, current loop, outputs. */
void dmc_fw_tick(dmc_fw_state* s, const dmc_fw_config* c, const dmc_fw_inputs* in, dmc_fw_outputs* out) {
  ++s->tick;
  if (s->faults & DMC_FW_FAULT_CONFIG) {
    hold_config_fault(s, out);
    return;
  }
  bool arith = false;
  uint16_t limits = 0;
  const bool calibrating = s->calibration_left != 0u;
  sense(s, c, in, &arith);
  if ((s->tick & 15u) == 0u) supervise(s, c, in);
  protect(s, c, calibrating);
  const uint8_t mode = mode_in_force(s);
  int32_t i_ref;
  switch (mode) {
    case DMC_FW_MODE_CURRENT_TORQUE: i_ref = reference_current_torque(s, c, &limits, &arith); break;
    case DMC_FW_MODE_POSITION: i_ref = reference_position(s, c, &limits, &arith); break;
    case DMC_FW_MODE_DAMP: i_ref = reference_damp(s, c, &arith); break;
    default: i_ref = 0; break; /* OFF (bridge off) and BRAKE (windings shorted): no current loop */
  }
  i_ref = bumpless_transfer(s, c, mode, s->faults != 0u, i_ref, &arith);
  i_ref = limit_current(c, i_ref, s->derate != 0u, &limits);
  const int32_t duty = drive_current(s, c, mode, i_ref, &limits);
  if (arith) limits |= DMC_FW_LIMIT_ARITHMETIC;
  s->limits = limits;
  write_outputs(s, mode, duty, out);
}

/* ---- commands and state ----------------------------------------------------------------------------- */

/* INT32_MIN / INT32_MAX: what an out-of-range float gives in a sender's saturating conversion, and a NaN
 * on x86 (cvttsd2si: INT32_MIN; ARM's VCVT gives 0 for a NaN, which no receiver can tell from a real 0).
 * No real reference or gain reaches them, and clamped they would become full-scale commands. */
static bool rail32(int32_t x) { return x == INT32_MIN || x == INT32_MAX; }

/* What only the receiver can judge of a well-formed frame: that it is for this joint, newer than the
 * command in force (unless it is a restart: see dmc_fw_receive in joint_controller.h), and inside what
 * the joint accepts at all. */
static dmc_fw_rx_result validate_command(const dmc_fw_state* s, const dmc_fw_config* c, const dmc_fw_command* k,
                                         uint8_t joint) {
  if (joint != c->joint_id) return DMC_FW_RX_WRONG_JOINT;
  /* An explicit restart passes the replay check: once the watchdog has expired, a frame that clears the
   * faults is accepted whatever its seq (a restarted sender counts from 1 again). Any other old frame
   * arriving that late is still stale. */
  const bool restart = s->ticks_since_cmd > c->watchdog_ticks && (k->flags & DMC_FW_FLAG_CLEAR_FAULTS) != 0u;
  if (s->have_cmd && !restart) {
    const uint16_t d = (uint16_t)(k->seq - s->cmd.seq); /* newer modulo 2^16: 1 .. 32767 ahead */
    if (d == 0u || d >= 0x8000u) return DMC_FW_RX_STALE;
  }
  const bool bad_mode = k->mode >= DMC_FW_MODE_COUNT;
  const bool bad_gain = k->kp_q16 < 0 || k->kd_q16 < 0;
  const bool bad_flags = (k->flags & (uint8_t)~DMC_FW_FLAGS_KNOWN) != 0u;
  const bool far = (int64_t)k->q_ref_q24 < (int64_t)c->q_min_q24 - c->q_margin_q24 ||
                   (int64_t)k->q_ref_q24 > (int64_t)c->q_max_q24 + c->q_margin_q24;
  const bool garbage = rail32(k->q_ref_q24) || rail32(k->dq_ref_q16) || rail32(k->tau_ref_q16) ||
                       rail32(k->kp_q16) || rail32(k->kd_q16);
  return bad_mode || bad_gain || bad_flags || far || garbage ? DMC_FW_RX_OUT_OF_RANGE : DMC_FW_RX_OK;
}

/* A rejected frame is counted by its reason (and changes nothing else). */
static void count_rejection(dmc_fw_rx_stats* rx, dmc_fw_rx_result r) {
  switch (r) {
    case DMC_FW_RX_OK: break;
    case DMC_FW_RX_BAD_LENGTH: inc16(&rx->bad_length); break;
    case DMC_FW_RX_BAD_HEADER: inc16(&rx->bad_header); break;
    case DMC_FW_RX_BAD_CRC: inc16(&rx->bad_crc); break;
    case DMC_FW_RX_WRONG_JOINT: inc16(&rx->wrong_joint); break;
    case DMC_FW_RX_STALE: inc16(&rx->stale); break;
    case DMC_FW_RX_OUT_OF_RANGE: inc16(&rx->out_of_range); break;
  }
}

/* An accepted command's references clamped into what the joint can do; returns the limits that acted. */
static uint16_t clamp_command(const dmc_fw_config* c, dmc_fw_command* k) {
  uint16_t lim = 0;
  bool hit = false;
  k->q_ref_q24 = dmc_fw_clamp(k->q_ref_q24, c->q_min_q24, c->q_max_q24, &hit);
  if (hit) lim |= DMC_FW_LIMIT_POSITION;
  hit = false;
  k->dq_ref_q16 = dmc_fw_clamp(k->dq_ref_q16, -c->dq_max_q16, c->dq_max_q16, &hit);
  if (hit) lim |= DMC_FW_LIMIT_VELOCITY;
  hit = false;
  k->tau_ref_q16 = dmc_fw_clamp(k->tau_ref_q16, -c->torque_max_q16, c->torque_max_q16, &hit);
  if (hit) lim |= DMC_FW_LIMIT_TORQUE;
  hit = false;
  k->kp_q16 = dmc_fw_clamp(k->kp_q16, 0, c->kp_max_q16, &hit);
  k->kd_q16 = dmc_fw_clamp(k->kd_q16, 0, c->kd_max_q16, &hit);
  if (hit) lim |= DMC_FW_LIMIT_GAIN;
  return lim;
}

/* The clamped command goes into force: the extrapolation step, the watchdog restarted. */
static void apply_command(dmc_fw_state* s, const dmc_fw_config* c, const dmc_fw_command* k, uint16_t lim) {
  s->cmd = *k;
  s->cmd_limits = lim;
  /* dq_ref * dt in Q40 (config check bounds it inside int32). */
  s->q_step_q40 = (int32_t)dmc_fw_round_shift((int64_t)k->dq_ref_q16 * c->inv_tick_rate_q32, 8);
  s->ticks_since_cmd = 0;
  s->have_cmd = 1;
  inc16(&s->rx.accepted);
  if (k->flags & DMC_FW_FLAG_CLEAR_FAULTS) dmc_fw_clear_faults(s);
}

dmc_fw_rx_result dmc_fw_receive(dmc_fw_state* s, const dmc_fw_config* c, const uint8_t* frame, size_t len) {
  dmc_fw_command k;
  uint8_t joint = 0;
  dmc_fw_rx_result r = dmc_fw_decode_command(frame, len, &k, &joint);
  if (r == DMC_FW_RX_OK) r = validate_command(s, c, &k, joint);
  if (r != DMC_FW_RX_OK) {
    count_rejection(&s->rx, r);
    return r;
  }
  const uint16_t lim = clamp_command(c, &k);
  apply_command(s, c, &k, lim);
  return r;
}

size_t dmc_fw_write_state(const dmc_fw_state* s, const dmc_fw_config* c, uint8_t* buf, size_t cap) {
  dmc_fw_state_frame f;
  bool arith = false;
  const uint32_t rejected = (uint32_t)s->rx.bad_length + s->rx.bad_header + s->rx.bad_crc + s->rx.wrong_joint +
                            s->rx.stale + s->rx.out_of_range;
  f.joint_id = c->joint_id;
  f.seq = s->cmd.seq;
  f.mode = s->mode;
  f.config_error = s->config_error;
  f.limits = s->limits;
  f.faults = s->faults;
  f.rejected = (uint16_t)(rejected > 0xFFFFu ? 0xFFFFu : rejected);
  f.tick = s->tick;
  f.q_q24 = s->q_q24;
  f.dq_q16 = s->dq_q16;
  f.i_q16 = s->i_q16;
  f.tau_q16 = dmc_fw_mul(c->kt_r_q16, s->i_q16, 16, &arith);
  return dmc_fw_encode_state(&f, buf, cap);
}
