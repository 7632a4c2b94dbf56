/* dmc joint controller: one instance per joint, ticked at the current-loop rate (40 kHz).
 *
 * The law (paper eq. 7), in CURRENT_TORQUE mode:
 *     i_ref = tau_ref / (Kt r) + P (q_ref - q) + D (dq_ref - dq)
 * (+ an optional gear-friction feed-forward, below) followed by a current PI loop with R*i_ref and back-EMF feed-forward that produces the voltage / PWM duty.
 *
 * Hardware seam: dmc_fw_tick() takes the sampled inputs (current ADC counts, bus-voltage ADC counts, the raw
 * 16-bit motor-encoder counter) and returns the outputs (duty, enable, status). A board support package,
 * the host tests and the co-simulation all drive the same code. No heap, no floating point, no globals:
 * the caller owns one dmc_fw_config and one dmc_fw_state per joint.
 *
 * All fixed-point formats: see fixed.h. Units in names: _q24 rad (Q8.24), _q16 SI unit in Q16.16.
 */
#ifndef DMC_FW_JOINT_CONTROLLER_H
#define DMC_FW_JOINT_CONTROLLER_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define DMC_FW_CONFIG_MAGIC 0x444D4302u /* "DMC" + layout version 2 (friction compensation) */

typedef enum {
  DMC_FW_MODE_OFF = 0,            /* bridge disabled: no current can flow */
  DMC_FW_MODE_DAMP = 1,           /* safe state: i_ref = -damp_kd * dq */
  DMC_FW_MODE_POSITION = 2,       /* stiff PD, no torque feed-forward (the baseline a compliance loop drives) */
  DMC_FW_MODE_CURRENT_TORQUE = 3, /* the paper's current-based torque control with low P/D */
  DMC_FW_MODE_BRAKE = 4,          /* bridge enabled at zero volts: windings shorted (DMC_FW_BRAKE_FAULTS) */
  DMC_FW_MODE_COUNT = 5
} dmc_fw_mode;

/* Which limits were active in the last tick (outputs.limits, state frames). */
enum {
  DMC_FW_LIMIT_TORQUE = 1u << 0,     /* tau_ref clamped to +-torque_max */
  DMC_FW_LIMIT_CURRENT = 1u << 1,    /* i_ref clamped to the current limit */
  DMC_FW_LIMIT_THERMAL = 1u << 2,    /* current limit derated to the continuous rating by I^2 t */
  DMC_FW_LIMIT_VOLTAGE = 1u << 3,    /* voltage command clamped to duty_max * V_bus */
  DMC_FW_LIMIT_POSITION = 1u << 4,   /* position reference clamped to [q_min, q_max], or its outward
                                        velocity reference dropped there */
  DMC_FW_LIMIT_VELOCITY = 1u << 5,   /* velocity reference clamped to +-dq_max */
  DMC_FW_LIMIT_GAIN = 1u << 6,       /* P or D clamped to kp_max / kd_max */
  DMC_FW_LIMIT_INTEGRATOR = 1u << 7, /* current-PI integrator frozen (anti-windup) */
  DMC_FW_LIMIT_ARITHMETIC = 1u << 8, /* an intermediate value saturated its fixed-point range */
  DMC_FW_LIMIT_FRICTION_COMP = 1u << 9 /* the friction feed-forward clamped to +-fc_max */
};

/* Faults: latched until dmc_fw_clear_faults(). The mode under a fault, the first rule that applies:
 * - a commanded OFF stays OFF (a configuration fault, though, shorts the windings whatever the command);
 * - BRAKE after a fault that makes the current or velocity measurement untrustworthy
 *   (DMC_FW_SENSOR_FAULTS: encoder jump, ADC saturation, configuration, calibration): DAMP needs both;
 * - DAMP after a current fault (DMC_FW_CURRENT_FAULTS: over-current, I^2 t), even with BRAKE commanded:
 *   only the current loop bounds the current, shorted windings carry the back-EMF's uncontrolled;
 * - BRAKE when BRAKE is commanded (DAMP brakes about 12x weaker than shorted windings) or after
 *   over-voltage (DAMP's current loop brakes by regenerating into the bus; shorted windings dissipate in
 *   the motor): DMC_FW_BRAKE_FAULTS are the faults that pick BRAKE by themselves;
 * - DAMP otherwise.
 * A fault's mode acts at once: no bumpless blend (one in progress is cancelled), and on a change of mode
 * the current-PI integrator is cleared, so a trip drops the current reference on the tripping tick.
 * Faults that leave the position or the current offset wrong (encoder jump, calibration, configuration)
 * are cleared only by re-homing (dmc_fw_rehome, or dmc_fw_init at power-up): clearing cannot make a wrong
 * angle right. */
enum {
  DMC_FW_FAULT_OVERCURRENT = 1u << 0,    /* |i| > current_trip for overcurrent_ticks */
  DMC_FW_FAULT_ENCODER_JUMP = 1u << 1,   /* encoder moved more than encoder_max_step in one tick */
  DMC_FW_FAULT_ADC_SATURATION = 1u << 2, /* current ADC at a rail for adc_saturation_ticks */
  DMC_FW_FAULT_THERMAL = 1u << 3,        /* I^2 t above its trip level */
  DMC_FW_FAULT_WATCHDOG = 1u << 4,       /* no valid command for watchdog_ticks while active */
  DMC_FW_FAULT_UNDERVOLTAGE = 1u << 5,
  DMC_FW_FAULT_OVERVOLTAGE = 1u << 6,
  DMC_FW_FAULT_CONFIG = 1u << 7,         /* the configuration failed dmc_fw_config_check() (not clearable;
                                            which check: dmc_fw_state.config_error, state frame byte 7) */
  DMC_FW_FAULT_CALIBRATION = 1u << 8     /* start-up ADC offset outside nominal +- tolerance, or an
                                            over-current measured while it was calibrated */
};
#define DMC_FW_SENSOR_FAULTS \
  (DMC_FW_FAULT_ENCODER_JUMP | DMC_FW_FAULT_ADC_SATURATION | DMC_FW_FAULT_CONFIG | DMC_FW_FAULT_CALIBRATION)
/* The faults that force BRAKE rather than DAMP (see above). */
#define DMC_FW_BRAKE_FAULTS (DMC_FW_SENSOR_FAULTS | DMC_FW_FAULT_OVERVOLTAGE)
/* The faults under which only the current loop may drive the windings (see above). */
#define DMC_FW_CURRENT_FAULTS (DMC_FW_FAULT_OVERCURRENT | DMC_FW_FAULT_THERMAL)
#define DMC_FW_PERMANENT_FAULTS (DMC_FW_FAULT_ENCODER_JUMP | DMC_FW_FAULT_CONFIG | DMC_FW_FAULT_CALIBRATION)

/* Fixed-point parameters. Build them with dmc_fw_config_from_physical() (host, config_host.h). */
typedef struct {
  uint32_t magic;                 /* DMC_FW_CONFIG_MAGIC */
  uint8_t joint_id;               /* frames for another id are rejected */
  uint8_t reserved[3];
  int32_t tick_rate_hz;           /* current-loop rate */
  /* sensing */
  int32_t rad_per_count_q48;      /* joint angle per motor-encoder count, Q48 */
  int32_t vel_per_count_q32;      /* joint rad/s of one count per tick (rad_per_count * tick_rate), Q32 */
  int32_t encoder_max_step;       /* counts per tick; more is an encoder fault */
  int32_t vel_alpha_q30;          /* velocity low-pass: y += alpha (x - y) */
  int32_t amp_per_count_q24;      /* current per ADC count, Q24 (< 0.25 A/count: |i| < 16384 A) */
  int32_t adc_offset_nominal;     /* ADC counts at zero current before calibration */
  int32_t adc_max;                /* full-scale ADC count (e.g. 4095) */
  int32_t adc_calibration_ticks;  /* ticks averaged for the offset at start-up (bridge off) */
  int32_t adc_offset_tolerance;   /* calibrated offset must be within nominal +- this */
  int32_t volt_per_count_q24;     /* bus voltage per ADC count, Q24 (< 0.25 V/count) */
  /* motor and gear */
  int32_t inv_kt_r_q16;           /* A per joint Nm: 1 / (Kt r) */
  int32_t kt_r_q16;               /* joint Nm per A: Kt r */
  int32_t ke_r_q16;               /* back-EMF volts per joint rad/s: Ke r */
  int32_t resistance_q16;         /* ohm */
  /* current loop */
  int32_t pi_kp_q16;              /* V/A */
  int32_t pi_ki_q16;              /* V/A per tick */
  int32_t duty_max_q15;
  /* limits */
  int32_t current_max_q16;        /* peak current reference */
  int32_t current_continuous_q16; /* the I^2 t derating level */
  int32_t current_trip_q16;       /* measured current that trips */
  int32_t torque_max_q16;
  int32_t q_min_q24, q_max_q24;
  int32_t q_margin_q24;           /* commands further outside [q_min, q_max] than this are rejected */
  int32_t dq_max_q16;
  int32_t kp_max_q16, kd_max_q16; /* A/rad, A/(rad/s) */
  int32_t damp_kd_q16;            /* A/(rad/s) in DAMP */
  int32_t vbus_min_q16, vbus_max_q16;
  int64_t i2t_limit_q16;          /* A^2 ticks above the continuous level before derating */
  int64_t i2t_trip_q16;           /* ... before the thermal fault */
  int64_t i2_continuous_q16;      /* current_continuous^2, A^2 */
  /* Gear-friction compensation (backdrivability; commanded per frame by DMC_FW_FLAG_FRICTION_COMP, in
   * CURRENT_TORQUE only): i_fc = fc_coulomb sat(dq / band) + fc_viscous dq, clamped to +-fc_max. The
   * linear zone (band) keeps it from chattering on velocity noise at rest. Keep the joint's net damping
   * positive: fc_viscous below the gear's viscous friction, and fc_coulomb / band below the slope of its
   * Coulomb friction at rest (a band no narrower than the gear's stiction transition). Switching the flag
   * steps i_ref by at most fc_max (no blend: it is a small current by construction). The feed-forward is
   * computed in the 2.5 kHz supervision slot from the filtered velocity of that tick and held in between:
   * friction changes with the velocity on mechanical time scales, and at the tick rate the law alone cost
   * a sixth of the tick's instruction budget. */
  int32_t fc_coulomb_q16;         /* A: Coulomb friction / (Kt r) */
  int32_t fc_viscous_q16;         /* A per rad/s: viscous friction / (Kt r) */
  int32_t fc_inv_band_q16;        /* 1 / band, per rad/s (0: Coulomb term off) */
  int32_t fc_max_q16;             /* A */
  /* timing */
  int32_t inv_tick_rate_q32;      /* 2^32 / tick_rate */
  uint32_t watchdog_ticks;
  uint32_t extrapolation_ticks;   /* the reference is extrapolated with dq_ref for at most this long */
  uint32_t blend_ticks;           /* bumpless-transfer length on mode changes */
  uint16_t overcurrent_ticks;
  uint16_t adc_saturation_ticks;
} dmc_fw_config;

/* A decoded, validated command. */
typedef struct {
  uint16_t seq;
  uint8_t mode;
  uint8_t flags;
  int32_t q_ref_q24;
  int32_t dq_ref_q16;
  int32_t tau_ref_q16;
  int32_t kp_q16;
  int32_t kd_q16;
} dmc_fw_command;

/* Sampled inputs of one tick. */
typedef struct {
  uint16_t adc_current; /* phase-current ADC counts */
  uint16_t adc_vbus;    /* bus-voltage ADC counts */
  uint16_t encoder;     /* raw 16-bit motor-encoder counter (wraps) */
} dmc_fw_inputs;

typedef struct {
  int16_t duty_q15;     /* signed duty, fraction of the bus voltage */
  uint8_t pwm_enable;   /* 0: bridge off (high impedance) */
  uint8_t mode;         /* mode in force */
  int32_t v_cmd_q16;    /* voltage command */
  int32_t i_ref_q16;    /* current reference */
  uint16_t limits;      /* DMC_FW_LIMIT_* active this tick */
  uint16_t faults;      /* DMC_FW_FAULT_* latched */
} dmc_fw_outputs;

/* Receive statistics: every rejected frame is counted by reason. */
typedef struct {
  uint16_t accepted;
  uint16_t bad_length;
  uint16_t bad_header;   /* magic, version, type */
  uint16_t bad_crc;
  uint16_t wrong_joint;
  uint16_t stale;        /* sequence number not newer than the last accepted (replay; a restart, a fault-
                            clearing frame after the watchdog expired, passes: see dmc_fw_receive) */
  uint16_t out_of_range; /* invalid mode, unknown flag bits, negative gain, position far outside the joint
                            range, a reference or gain at INT32_MIN / INT32_MAX (a saturated float conversion
                            at the sender, or an x86 NaN) */
} dmc_fw_rx_stats;

typedef struct {
  /* sensing */
  int32_t enc_count;     /* accumulated motor counts since init */
  int32_t q0_q24;        /* angle at init */
  int32_t q_q24;
  int32_t dq_q16;        /* filtered */
  int32_t i_q16;         /* measured */
  int32_t vbus_q16;      /* measured (2.5 kHz) */
  int32_t vbus_ctl_q16;  /* measured, bounded by vbus_max: what the duty is computed with */
  int32_t v_max_q16;     /* duty_max * vbus_ctl */
  int32_t adc_offset;
  uint32_t adc_sum;
  uint16_t enc_last;
  uint16_t calibration_left;
  /* command in force */
  dmc_fw_command cmd;
  uint16_t cmd_limits;   /* DMC_FW_LIMIT_* applied when the command in force was accepted (clamps) */
  uint16_t duty_den;     /* vbus_ctl >> 7 (< 2^16 for vbus <= 120 V): the duty's divisor, at 2.5 kHz */
  int32_t q_step_q40;    /* dq_ref * dt of the command in force, Q40 rad per tick (extrapolation) */
  uint32_t ticks_since_cmd;
  uint8_t have_cmd;
  uint8_t mode;          /* mode in force (commanded mode, overridden by faults) */
  uint16_t faults;
  uint16_t limits;
  uint16_t blend_left;
  int32_t blend_offset_q16;
  /* current loop */
  int32_t i_ref_q16;
  int32_t integ_q16;
  int32_t v_q16;
  int64_t i2t_q16;
  int32_t fc_i_q16;      /* gear-friction feed-forward (2.5 kHz), used while the command asks for it */
  uint8_t derate;        /* I^2 t above its limit: current limit derated */
  uint8_t fc_clamped;    /* fc_i_q16 was clamped to +-fc_max */
  uint8_t config_error;  /* dmc_fw_config_error of the configuration at init (DMC_FW_FAULT_CONFIG's reason;
                            here, it fills what was padding on the target) */
  uint8_t overcurrent_calibrating; /* the over-current run in progress had a sample while the offset was
                                      calibrated (the last padding byte before overcurrent_count) */
  uint16_t overcurrent_count;
  uint16_t adc_rail_count;
  uint32_t tick;
  dmc_fw_rx_stats rx;
} dmc_fw_state;

/* Why dmc_fw_config_check() rejected a configuration: the first check that failed (moteus: errc). The
 * numbers are part of the interface (a board may report them): append new codes, never renumber. Each
 * code is named for the field(s) it checks; the host's dmc_fw_config_error_name() / _description()
 * (config_host.h) spell them out. */
typedef enum {
  DMC_FW_CONFIG_OK = 0,
  DMC_FW_CONFIG_NULL = 1,                   /* no configuration at all */
  DMC_FW_CONFIG_MAGIC_MISMATCH = 2,         /* magic != DMC_FW_CONFIG_MAGIC (another layout version) */
  DMC_FW_CONFIG_TICK_RATE = 3,              /* tick_rate_hz > 0 */
  DMC_FW_CONFIG_ADC_MAX = 4,                /* adc_max > 0 */
  DMC_FW_CONFIG_ADC_CALIBRATION_TICKS = 5,  /* 0 <= adc_calibration_ticks <= 65535 */
  DMC_FW_CONFIG_RAD_PER_COUNT = 6,          /* rad_per_count_q48 > 0 */
  DMC_FW_CONFIG_VEL_PER_COUNT = 7,          /* vel_per_count_q32 > 0 */
  DMC_FW_CONFIG_ENCODER_MAX_STEP = 8,       /* 0 < encoder_max_step < 16384 */
  DMC_FW_CONFIG_AMP_PER_COUNT = 9,          /* 0 < amp_per_count_q24 < 2^22 (0.25 A per count) */
  DMC_FW_CONFIG_VOLT_PER_COUNT = 10,        /* 0 < volt_per_count_q24 < 2^22 (0.25 V per count) */
  DMC_FW_CONFIG_VEL_ALPHA = 11,             /* 0 < vel_alpha_q30 <= 1 */
  DMC_FW_CONFIG_INV_KT_R = 12,              /* inv_kt_r_q16 > 0 */
  DMC_FW_CONFIG_KT_R = 13,                  /* kt_r_q16 > 0 */
  DMC_FW_CONFIG_KE_R = 14,                  /* ke_r_q16 >= 0 */
  DMC_FW_CONFIG_RESISTANCE = 15,            /* resistance_q16 >= 0 */
  DMC_FW_CONFIG_PI_KP = 16,                 /* pi_kp_q16 >= 0 */
  DMC_FW_CONFIG_PI_KI = 17,                 /* pi_ki_q16 >= 0 */
  DMC_FW_CONFIG_DUTY_MAX = 18,              /* 0 < duty_max_q15 <= 32767 */
  DMC_FW_CONFIG_CURRENT_MAX = 19,           /* 0 < current_max <= 8000 A */
  DMC_FW_CONFIG_CURRENT_CONTINUOUS = 20,    /* 0 < current_continuous <= current_max */
  DMC_FW_CONFIG_CURRENT_TRIP = 21,          /* current_trip >= current_max */
  DMC_FW_CONFIG_I2_CONTINUOUS = 22,         /* i2_continuous_q16 == current_continuous^2 */
  DMC_FW_CONFIG_TORQUE_MAX = 23,            /* torque_max_q16 > 0 */
  DMC_FW_CONFIG_Q_ORDER = 24,               /* q_min < q_max */
  DMC_FW_CONFIG_Q_RANGE = 25,               /* -64 rad <= q_min, q_max <= 64 rad */
  DMC_FW_CONFIG_Q_MARGIN = 26,              /* 0 <= q_margin <= 16 rad */
  DMC_FW_CONFIG_DQ_MAX = 27,                /* 0 < dq_max_q16 < 2^24 */
  DMC_FW_CONFIG_KP_MAX = 28,                /* kp_max_q16 >= 0 */
  DMC_FW_CONFIG_KD_MAX = 29,                /* kd_max_q16 >= 0 */
  DMC_FW_CONFIG_DAMP_KD = 30,               /* damp_kd_q16 >= 0 */
  DMC_FW_CONFIG_FC_COULOMB = 31,            /* fc_coulomb_q16 >= 0 */
  DMC_FW_CONFIG_FC_VISCOUS = 32,            /* fc_viscous_q16 >= 0 */
  DMC_FW_CONFIG_FC_INV_BAND = 33,           /* fc_inv_band_q16 >= 0 */
  DMC_FW_CONFIG_FC_MAX = 34,                /* 0 <= fc_max <= current_max */
  DMC_FW_CONFIG_VBUS_MIN = 35,              /* vbus_min_q16 > 0 */
  DMC_FW_CONFIG_VBUS_MAX = 36,              /* vbus_min < vbus_max <= 120 V */
  DMC_FW_CONFIG_I2T_LIMIT = 37,             /* i2t_limit_q16 > 0 */
  DMC_FW_CONFIG_I2T_TRIP = 38,              /* i2t_limit <= i2t_trip <= 2^60 */
  DMC_FW_CONFIG_INV_TICK_RATE = 39,         /* 0 < inv_tick_rate_q32 < 2^24 */
  DMC_FW_CONFIG_REFERENCE_STEP = 40,        /* dq_max * dt < 2^-9 rad per tick (fits Q40 in int32) */
  DMC_FW_CONFIG_EXTRAPOLATION_TICKS = 41,   /* extrapolation_ticks < 4096 */
  DMC_FW_CONFIG_BLEND_TICKS = 42,           /* blend_ticks <= 32767 */
  DMC_FW_CONFIG_OVERCURRENT_TICKS = 43,     /* overcurrent_ticks > 0 */
  DMC_FW_CONFIG_ADC_SATURATION_TICKS = 44,  /* adc_saturation_ticks > 0 */
  DMC_FW_CONFIG_WATCHDOG_TICKS = 45,        /* watchdog_ticks > 0 */
  DMC_FW_CONFIG_ADC_OFFSET_NOMINAL = 46,    /* 0 < adc_offset_nominal < adc_max (|adc - offset| < 2^16) */
  DMC_FW_CONFIG_ADC_MAX_16_BIT = 47,        /* adc_max <= 65535 (above, the 16-bit ADC never reads a rail) */
  DMC_FW_CONFIG_ADC_OFFSET_TOLERANCE = 48,  /* adc_offset_tolerance >= 0 (below, every calibration faults) */
  DMC_FW_CONFIG_WATCHDOG_TICKS_MAX = 49,    /* watchdog_ticks <= 2^31 (its counter must not wrap) */
  DMC_FW_CONFIG_OFFSET_TOLERANCE_TRIP = 50, /* adc_offset_tolerance * amp_per_count < current_trip (an offset
                                               inside its tolerance never reads as an over-current while it
                                               is calibrated, see DMC_FW_FAULT_CALIBRATION) */
  DMC_FW_CONFIG_ERROR_COUNT = 51            /* one past the last code */
} dmc_fw_config_error;

/* Cheap validation of a configuration, the only one (dmc_fw_init runs it and faults on anything but OK):
 * DMC_FW_CONFIG_OK if usable, else the first check that failed. */
dmc_fw_config_error dmc_fw_config_check(const dmc_fw_config* c);

/* Start in OFF with the ADC-offset calibration running. `encoder` is the raw counter now and q_init_q24
 * the absolute joint angle now (from an absolute encoder or the simulator). For power-up: every state
 * field starts from zero, the I^2 t estimate too (a cold motor). */
void dmc_fw_init(dmc_fw_state* s, const dmc_fw_config* c, uint16_t encoder, int32_t q_init_q24);

/* Re-homing of a running joint (after an encoder jump, a calibration or configuration fault, or a new
 * configuration): dmc_fw_init, except that the I^2 t estimate (bounded to the configuration's range; its
 * thermal fault and derating follow from it at once; under a configuration that fails its check it is
 * kept unbounded for the next re-homing, the joint shorted meanwhile), the receive statistics and the tick
 * counter are kept. The winding does not cool because the controller restarted: a fresh I^2 t budget would let a
 * hot motor take the peak current again for the whole trip time. */
void dmc_fw_rehome(dmc_fw_state* s, const dmc_fw_config* c, uint16_t encoder, int32_t q_init_q24);

/* One current-loop period. */
void dmc_fw_tick(dmc_fw_state* s, const dmc_fw_config* c, const dmc_fw_inputs* in, dmc_fw_outputs* out);

/* Result of dmc_fw_receive(). */
typedef enum {
  DMC_FW_RX_OK = 0,
  DMC_FW_RX_BAD_LENGTH,
  DMC_FW_RX_BAD_HEADER,
  DMC_FW_RX_BAD_CRC,
  DMC_FW_RX_WRONG_JOINT,
  DMC_FW_RX_STALE,
  DMC_FW_RX_OUT_OF_RANGE
} dmc_fw_rx_result;

/* Decode, validate and apply a command frame (protocol.h). A rejected frame changes nothing but the
 * statistics: the last good command stays in force. A frame is STALE unless its seq is 1 .. 32767 ahead of
 * the command in force (replay protection), except an explicit restart: once the watchdog has expired (no
 * command for more than watchdog_ticks), a frame with DMC_FW_FLAG_CLEAR_FAULTS is accepted whatever its
 * seq, so that a restarted sender is not locked out; any other frame arriving that late is still stale. */
dmc_fw_rx_result dmc_fw_receive(dmc_fw_state* s, const dmc_fw_config* c, const uint8_t* frame, size_t len);

/* Encode the state frame (protocol.h) into buf; returns its length, or 0 if cap is too small. */
size_t dmc_fw_write_state(const dmc_fw_state* s, const dmc_fw_config* c, uint8_t* buf, size_t cap);

/* Clear latched faults except DMC_FW_PERMANENT_FAULTS (the mode then follows the command again). */
void dmc_fw_clear_faults(dmc_fw_state* s);

#ifdef __cplusplus
}
#endif

#endif /* DMC_FW_JOINT_CONTROLLER_H */
