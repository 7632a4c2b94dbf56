/* Physical (SI) configuration -> fixed-point dmc_fw_config. Host only (uses double and stdio). */
#include "dmc_fw/config_host.h"
#include "dmc_fw/fixed.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

int dmc_fw_to_q(double value, int frac_bits, int32_t* out) {
  if (!isfinite(value)) return -1;
  const double scaled = floor(ldexp(value, frac_bits) + 0.5); /* nearest, ties toward +inf (as the target) */
  if (scaled > (double)INT32_MAX || scaled < (double)INT32_MIN) return -1;
  *out = (int32_t)scaled;
  return 0;
}

double dmc_fw_from_q(int64_t value, int frac_bits) { return ldexp((double)value, -frac_bits); }

/* ---- dmc_fw_config_error: names and descriptions (host only: the target carries no strings) --------- */

typedef struct {
  const char* name;
  const char* description;
} config_error_text;

#define CONFIG_ERROR(code, what) [DMC_FW_CONFIG_##code] = {"DMC_FW_CONFIG_" #code, what}
static const config_error_text config_error_texts[DMC_FW_CONFIG_ERROR_COUNT] = {
    CONFIG_ERROR(OK, "the configuration is usable"),
    CONFIG_ERROR(NULL, "no configuration"),
    CONFIG_ERROR(MAGIC_MISMATCH, "magic must be DMC_FW_CONFIG_MAGIC (another config layout version)"),
    CONFIG_ERROR(TICK_RATE, "tick_rate_hz must be > 0"),
    CONFIG_ERROR(ADC_MAX, "adc_max must be > 0"),
    CONFIG_ERROR(ADC_CALIBRATION_TICKS, "adc_calibration_ticks must be 0 .. 65535"),
    CONFIG_ERROR(RAD_PER_COUNT, "rad_per_count_q48 must be > 0"),
    CONFIG_ERROR(VEL_PER_COUNT, "vel_per_count_q32 must be > 0"),
    CONFIG_ERROR(ENCODER_MAX_STEP, "encoder_max_step must be 1 .. 16383 counts per tick"),
    CONFIG_ERROR(AMP_PER_COUNT, "amp_per_count_q24 must be in (0, 0.25) A per count"),
    CONFIG_ERROR(VOLT_PER_COUNT, "volt_per_count_q24 must be in (0, 0.25) V per count"),
    CONFIG_ERROR(VEL_ALPHA, "vel_alpha_q30 must be in (0, 1]"),
    CONFIG_ERROR(INV_KT_R, "inv_kt_r_q16 must be > 0"),
    CONFIG_ERROR(KT_R, "kt_r_q16 must be > 0"),
    CONFIG_ERROR(KE_R, "ke_r_q16 must be >= 0"),
    CONFIG_ERROR(RESISTANCE, "resistance_q16 must be >= 0"),
    CONFIG_ERROR(PI_KP, "pi_kp_q16 must be >= 0"),
    CONFIG_ERROR(PI_KI, "pi_ki_q16 must be >= 0"),
    CONFIG_ERROR(DUTY_MAX, "duty_max_q15 must be 1 .. 32767"),
    CONFIG_ERROR(CURRENT_MAX, "current_max_q16 must be in (0, 8000] A"),
    CONFIG_ERROR(CURRENT_CONTINUOUS, "current_continuous_q16 must be in (0, current_max]"),
    CONFIG_ERROR(CURRENT_TRIP, "current_trip_q16 must be >= current_max"),
    CONFIG_ERROR(I2_CONTINUOUS, "i2_continuous_q16 must be current_continuous^2"),
    CONFIG_ERROR(TORQUE_MAX, "torque_max_q16 must be > 0"),
    CONFIG_ERROR(Q_ORDER, "q_min_q24 must be < q_max_q24"),
    CONFIG_ERROR(Q_RANGE, "q_min_q24 and q_max_q24 must be within +-64 rad"),
    CONFIG_ERROR(Q_MARGIN, "q_margin_q24 must be in [0, 16] rad"),
    CONFIG_ERROR(DQ_MAX, "dq_max_q16 must be in (0, 256) rad/s"),
    CONFIG_ERROR(KP_MAX, "kp_max_q16 must be >= 0"),
    CONFIG_ERROR(KD_MAX, "kd_max_q16 must be >= 0"),
    CONFIG_ERROR(DAMP_KD, "damp_kd_q16 must be >= 0"),
    CONFIG_ERROR(FC_COULOMB, "fc_coulomb_q16 must be >= 0"),
    CONFIG_ERROR(FC_VISCOUS, "fc_viscous_q16 must be >= 0"),
    CONFIG_ERROR(FC_INV_BAND, "fc_inv_band_q16 must be >= 0"),
    CONFIG_ERROR(FC_MAX, "fc_max_q16 must be in [0, current_max]"),
    CONFIG_ERROR(VBUS_MIN, "vbus_min_q16 must be > 0"),
    CONFIG_ERROR(VBUS_MAX, "vbus_max_q16 must be in (vbus_min, 120] V"),
    CONFIG_ERROR(I2T_LIMIT, "i2t_limit_q16 must be > 0"),
    CONFIG_ERROR(I2T_TRIP, "i2t_trip_q16 must be in [i2t_limit, 2^60]"),
    CONFIG_ERROR(INV_TICK_RATE, "inv_tick_rate_q32 must be in (0, 2^24) (tick rate above 256 Hz)"),
    CONFIG_ERROR(REFERENCE_STEP, "dq_max * dt must be below 2^-9 rad per tick (lower dq_max or raise the tick rate)"),
    CONFIG_ERROR(EXTRAPOLATION_TICKS, "extrapolation_ticks must be < 4096"),
    CONFIG_ERROR(BLEND_TICKS, "blend_ticks must be <= 32767"),
    CONFIG_ERROR(OVERCURRENT_TICKS, "overcurrent_ticks must be > 0"),
    CONFIG_ERROR(ADC_SATURATION_TICKS, "adc_saturation_ticks must be > 0"),
    CONFIG_ERROR(WATCHDOG_TICKS, "watchdog_ticks must be > 0"),
    CONFIG_ERROR(ADC_OFFSET_NOMINAL, "adc_offset_nominal must be in (0, adc_max)"),
    CONFIG_ERROR(ADC_MAX_16_BIT, "adc_max must be <= 65535 (a 16-bit ADC reading)"),
    CONFIG_ERROR(ADC_OFFSET_TOLERANCE, "adc_offset_tolerance must be >= 0"),
    CONFIG_ERROR(WATCHDOG_TICKS_MAX, "watchdog_ticks must be <= 2^31 (the watchdog counter must not wrap)"),
    CONFIG_ERROR(OFFSET_TOLERANCE_TRIP, "adc_offset_tolerance * amp_per_count must be below current_trip (an offset "
                                        "inside its tolerance must not read as an over-current before it is calibrated)"),
};
#undef CONFIG_ERROR

static const config_error_text* config_error_text_of(dmc_fw_config_error code) {
  const unsigned i = (unsigned)code;
  return i < (unsigned)DMC_FW_CONFIG_ERROR_COUNT && config_error_texts[i].name ? &config_error_texts[i] : NULL;
}

const char* dmc_fw_config_error_name(dmc_fw_config_error code) {
  const config_error_text* t = config_error_text_of(code);
  return t ? t->name : "?";
}

const char* dmc_fw_config_error_description(dmc_fw_config_error code) {
  const config_error_text* t = config_error_text_of(code);
  return t ? t->description : "?";
}

/* JAXON-class defaults (see config_host.h): one table, copied. */
static const dmc_fw_physical_config physical_defaults = {
    .joint_id = 0,
    .tick_rate_hz = 40000.0,
    .frame_rate_hz = 500.0,
    .torque_constant = 0.0205,
    .gear_ratio = 240.0,
    .resistance = 0.2,
    .inductance = 5.0e-5,
    .encoder_counts_per_rev = 4096.0,   /* 1024-line encoder, quadrature */
    .adc_amp_per_count = 100.0 / 4096.0, /* +-50 A over 12 bits */
    .adc_offset_counts = 2048.0,
    .adc_max_counts = 4095.0,
    .adc_offset_tolerance_counts = 100.0,
    .adc_calibration_s = 0.01,
    .vbus_volt_per_count = 100.0 / 4096.0,
    .vbus_min = 40.0,
    .vbus_max = 95.0,
    .current_bandwidth_hz = 2000.0,
    .duty_max = 0.95,
    .current_max = 40.0,
    .current_continuous = 10.0,
    .current_trip = 48.0,
    .overcurrent_s = 100e-6,
    .i2t_limit = 300.0, /* e.g. 30 A for 0.37 s above 10 A continuous */
    .i2t_trip = 600.0,
    .torque_max = 200.0,
    .q_min = -M_PI,
    .q_max = M_PI,
    .q_margin = 0.2,
    .dq_max = 17.0,
    .kp_max = 2000.0, /* A/rad: stiff position control of a geared joint */
    .kd_max = 100.0,
    .damp_kd = 2.0,
    .velocity_cutoff_hz = 500.0,
    .encoder_max_speed = 40.0,
    .adc_saturation_s = 250e-6,
    .watchdog_s = 0.02, /* 10 missed 500 Hz frames */
    .blend_s = 0.002,
    .friction_comp_coulomb = 0.0,
    .friction_comp_viscous = 0.0,
    .friction_comp_band = 0.05,
    .friction_comp_max = 0.0,
};

void dmc_fw_physical_defaults(dmc_fw_physical_config* p) { *p = physical_defaults; }

/* ---- physical -> fixed point ------------------------------------------------------------------------ */

/* The first failure is reported (later ones are often its consequences); the steps below keep going so
 * that each can stay a straight list of fields, and nothing they compute is used once x->failed. */
typedef struct {
  char* err;
  size_t len;
  int failed;
} ctx_t;

static void fail(ctx_t* x, const char* field, const char* why, double value) {
  if (x->failed) return;
  x->failed = 1;
  if (x->err && x->len) snprintf(x->err, x->len, "%s = %g: %s", field, value, why);
}

/* Convert with range checks; `lo`/`hi` bound the physical value (inclusive). */
static int32_t conv(ctx_t* x, const char* field, double v, int frac, double lo, double hi) {
  int32_t out = 0;
  if (!isfinite(v)) fail(x, field, "not finite", v);
  else if (v < lo || v > hi) fail(x, field, "outside the allowed range", v);
  else if (dmc_fw_to_q(v, frac, &out) != 0) fail(x, field, "does not fit its fixed-point field", v);
  return out;
}

/* A duration in ticks, rounded; 0 when it is rejected (never an out-of-range conversion). */
static uint32_t ticks(ctx_t* x, const char* field, double seconds, double rate, double max_ticks) {
  const double t = floor(seconds * rate + 0.5);
  if (!isfinite(seconds) || seconds < 0.0) fail(x, field, "must be >= 0", seconds);
  else if (t > max_ticks) fail(x, field, "too long for its tick counter", seconds);
  else return (uint32_t)(t > 0.0 ? t : 0.0);
  return 0u;
}

/* A persistence in ticks for a uint16 counter: at least one tick (a shorter one means "at once"). */
static uint16_t persistence_ticks(ctx_t* x, const char* field, double seconds, double rate) {
  const uint32_t t = ticks(x, field, seconds, rate, 65535.0);
  return (uint16_t)(t < 1u ? 1u : t);
}

/* The values everything else is derived from; the conversion stops here if one is unusable. */
static void check_rates_and_motor(ctx_t* x, const dmc_fw_physical_config* p) {
  if (p->joint_id < 0 || p->joint_id > 255) fail(x, "joint_id", "must be 0..255", p->joint_id);
  if (!(p->tick_rate_hz >= 1000.0 && p->tick_rate_hz <= 200000.0))
    fail(x, "tick_rate_hz", "must be 1 kHz .. 200 kHz", p->tick_rate_hz);
  if (!(p->frame_rate_hz > 0.0 && p->frame_rate_hz <= p->tick_rate_hz))
    fail(x, "frame_rate_hz", "must be in (0, tick_rate_hz]", p->frame_rate_hz);
  if (!(p->torque_constant > 0.0)) fail(x, "torque_constant", "must be > 0", p->torque_constant);
  if (!(p->gear_ratio > 0.0)) fail(x, "gear_ratio", "must be > 0", p->gear_ratio);
  if (!(p->encoder_counts_per_rev >= 1.0))
    fail(x, "encoder_counts_per_rev", "must be >= 1", p->encoder_counts_per_rev);
  if (!(p->inductance > 0.0)) fail(x, "inductance", "must be > 0", p->inductance);
}

/* Encoder, velocity filter, current and bus-voltage ADCs. */
static void convert_sensing(ctx_t* x, const dmc_fw_physical_config* p, dmc_fw_config* c) {
  const double rate = p->tick_rate_hz, dt = 1.0 / rate;
  const double rad_per_count = 2.0 * M_PI / (p->encoder_counts_per_rev * p->gear_ratio);
  c->rad_per_count_q48 = conv(x, "encoder_counts_per_rev (rad per count)", rad_per_count, 48, 1e-12, 1e-5);
  c->vel_per_count_q32 = conv(x, "encoder_counts_per_rev (velocity per count per tick)", rad_per_count * rate, 32,
                              1e-12, 0.49);
  const double max_step = p->encoder_max_speed / rad_per_count * dt;
  if (!(max_step >= 1.0 && max_step < 16384.0))
    fail(x, "encoder_max_speed", "gives an encoder step outside 1 .. 16383 counts per tick", p->encoder_max_speed);
  else c->encoder_max_step = (int32_t)ceil(max_step);
  const double alpha = 1.0 - exp(-2.0 * M_PI * p->velocity_cutoff_hz * dt);
  if (!(p->velocity_cutoff_hz > 0.0)) fail(x, "velocity_cutoff_hz", "must be > 0", p->velocity_cutoff_hz);
  c->vel_alpha_q30 = conv(x, "velocity_cutoff_hz (alpha)", alpha, 30, 1e-9, 1.0);
  c->amp_per_count_q24 = conv(x, "adc_amp_per_count", p->adc_amp_per_count, 24, 1e-7, 0.2499);
  if (!(p->adc_max_counts >= 1.0 && p->adc_max_counts <= 65535.0))
    fail(x, "adc_max_counts", "must be 1 .. 65535", p->adc_max_counts);
  else c->adc_max = (int32_t)p->adc_max_counts;
  if (!(p->adc_offset_counts > 0.0 && p->adc_offset_counts < p->adc_max_counts))
    fail(x, "adc_offset_counts", "must be inside the ADC range", p->adc_offset_counts);
  else c->adc_offset_nominal = (int32_t)floor(p->adc_offset_counts + 0.5);
  const double tolerance = floor(p->adc_offset_tolerance_counts + 0.5);
  if (!(tolerance >= 0.0 && tolerance <= (double)INT32_MAX))
    fail(x, "adc_offset_tolerance_counts", "must be >= 0", p->adc_offset_tolerance_counts);
  else c->adc_offset_tolerance = (int32_t)tolerance;
  c->adc_calibration_ticks = (int32_t)ticks(x, "adc_calibration_s", p->adc_calibration_s, rate, 65535.0);
  if (c->adc_calibration_ticks < 1) fail(x, "adc_calibration_s", "must cover at least one tick", p->adc_calibration_s);
  c->volt_per_count_q24 = conv(x, "vbus_volt_per_count", p->vbus_volt_per_count, 24, 1e-6, 0.2499);
}

/* Motor and gear constants, and the current PI designed by pole-zero cancellation (Kp = L w, Ki = R w). */
static void convert_motor_and_current_loop(ctx_t* x, const dmc_fw_physical_config* p, dmc_fw_config* c) {
  const double rate = p->tick_rate_hz, dt = 1.0 / rate;
  const double kt_r = p->torque_constant * p->gear_ratio;
  c->inv_kt_r_q16 = conv(x, "torque_constant * gear_ratio (1/(Kt r))", 1.0 / kt_r, 16, 1e-4, 30000.0);
  c->kt_r_q16 = conv(x, "torque_constant * gear_ratio", kt_r, 16, 1e-4, 30000.0);
  c->ke_r_q16 = c->kt_r_q16; /* SI: the back-EMF constant equals the torque constant */
  c->resistance_q16 = conv(x, "resistance", p->resistance, 16, 1e-4, 1000.0);
  const double w = 2.0 * M_PI * p->current_bandwidth_hz;
  if (!(p->current_bandwidth_hz > 0.0 && p->current_bandwidth_hz <= rate / 10.0))
    fail(x, "current_bandwidth_hz", "must be in (0, tick_rate_hz / 10]", p->current_bandwidth_hz);
  c->pi_kp_q16 = conv(x, "current_bandwidth_hz (Kp = L w)", p->inductance * w, 16, 0.0, 30000.0);
  c->pi_ki_q16 = conv(x, "current_bandwidth_hz (Ki dt = R w dt)", p->resistance * w * dt, 16, 0.0, 30000.0);
  if (!(p->duty_max > 0.0 && p->duty_max < 1.0) || dmc_fw_to_q(p->duty_max, 15, &c->duty_max_q15) != 0)
    fail(x, "duty_max", "must be in (0, 1)", p->duty_max);
}

/* Current, torque, position, velocity and gain limits. */
static void convert_limits(ctx_t* x, const dmc_fw_physical_config* p, dmc_fw_config* c) {
  c->current_max_q16 = conv(x, "current_max", p->current_max, 16, 1e-3, 8000.0);
  c->current_continuous_q16 = conv(x, "current_continuous", p->current_continuous, 16, 1e-3, p->current_max);
  c->current_trip_q16 = conv(x, "current_trip", p->current_trip, 16, p->current_max, 10000.0);
  /* DMC_FW_CONFIG_OFFSET_TOLERANCE_TRIP, named by its physical fields */
  if (!(floor(p->adc_offset_tolerance_counts + 0.5) * p->adc_amp_per_count < p->current_trip))
    fail(x, "adc_offset_tolerance_counts", "times adc_amp_per_count must be below current_trip (an offset inside its "
         "tolerance must not read as an over-current before it is calibrated)", p->adc_offset_tolerance_counts);
  c->torque_max_q16 = conv(x, "torque_max", p->torque_max, 16, 1e-3, 30000.0);
  c->q_min_q24 = conv(x, "q_min", p->q_min, 24, -64.0, 64.0);
  c->q_max_q24 = conv(x, "q_max", p->q_max, 24, -64.0, 64.0);
  if (!(p->q_min < p->q_max)) fail(x, "q_min", "must be < q_max", p->q_min);
  c->q_margin_q24 = conv(x, "q_margin", p->q_margin, 24, 0.0, 16.0);
  c->dq_max_q16 = conv(x, "dq_max", p->dq_max, 16, 1e-3, 255.0);
  c->kp_max_q16 = conv(x, "kp_max", p->kp_max, 16, 0.0, 30000.0);
  c->kd_max_q16 = conv(x, "kd_max", p->kd_max, 16, 0.0, 30000.0);
  c->damp_kd_q16 = conv(x, "damp_kd", p->damp_kd, 16, 0.0, 30000.0);
}

/* Gear-friction feed-forward (see dmc_fw_config), in A through 1 / (Kt r). */
static void convert_friction_compensation(ctx_t* x, const dmc_fw_physical_config* p, dmc_fw_config* c) {
  const double kt_r = p->torque_constant * p->gear_ratio;
  c->fc_coulomb_q16 =
      conv(x, "friction_comp_coulomb / (Kt r)", p->friction_comp_coulomb / kt_r, 16, 0.0, p->current_max);
  c->fc_viscous_q16 = conv(x, "friction_comp_viscous / (Kt r)", p->friction_comp_viscous / kt_r, 16, 0.0, 30000.0);
  if ((p->friction_comp_coulomb > 0.0 || p->friction_comp_viscous > 0.0) && !(p->friction_comp_max > 0.0))
    fail(x, "friction_comp_max", "must be > 0 when friction_comp_coulomb or friction_comp_viscous is",
         p->friction_comp_max);
  if (p->friction_comp_coulomb > 0.0 && !(p->friction_comp_band > 0.0))
    fail(x, "friction_comp_band", "must be > 0 when friction_comp_coulomb is", p->friction_comp_band);
  c->fc_inv_band_q16 = p->friction_comp_coulomb > 0.0
                           ? conv(x, "friction_comp_band (1/band)", 1.0 / p->friction_comp_band, 16, 0.0, 30000.0)
                           : 0;
  c->fc_max_q16 = conv(x, "friction_comp_max / (Kt r)", p->friction_comp_max / kt_r, 16, 0.0, p->current_max);
}

/* Bus-voltage window and the I^2 t budget (A^2 ticks above the continuous rating). */
static void convert_bus_and_thermal(ctx_t* x, const dmc_fw_physical_config* p, dmc_fw_config* c) {
  const double rate = p->tick_rate_hz;
  c->vbus_min_q16 = conv(x, "vbus_min", p->vbus_min, 16, 1.0, 119.0);
  c->vbus_max_q16 = conv(x, "vbus_max", p->vbus_max, 16, p->vbus_min, 120.0);
  if (!(p->i2t_limit > 0.0 && p->i2t_trip >= p->i2t_limit && p->i2t_trip < 1e7)) {
    fail(x, "i2t_limit / i2t_trip", "need 0 < i2t_limit <= i2t_trip < 1e7 A^2 s", p->i2t_limit);
  } else {
    c->i2t_limit_q16 = (int64_t)floor(ldexp(p->i2t_limit * rate, 16) + 0.5);
    c->i2t_trip_q16 = (int64_t)floor(ldexp(p->i2t_trip * rate, 16) + 0.5);
  }
  c->i2_continuous_q16 = dmc_fw_round_shift((int64_t)c->current_continuous_q16 * c->current_continuous_q16, 16);
}

/* Tick counts: watchdog, reference extrapolation, bumpless blend, fault persistences. */
static void convert_timing(ctx_t* x, const dmc_fw_physical_config* p, dmc_fw_config* c) {
  const double rate = p->tick_rate_hz;
  c->inv_tick_rate_q32 = (int32_t)floor(ldexp(1.0 / rate, 32) + 0.5);
  c->watchdog_ticks = ticks(x, "watchdog_s", p->watchdog_s, rate, 2147483648.0); /* DMC_FW_CONFIG_WATCHDOG_TICKS_MAX */
  if (c->watchdog_ticks < 1) fail(x, "watchdog_s", "must cover at least one tick", p->watchdog_s);
  /* Range first: a slow frame rate gives more ticks than uint32 holds, and that conversion is undefined. */
  const double per_frame = floor(rate / p->frame_rate_hz + 0.5);
  if (!(per_frame < 4096.0)) fail(x, "frame_rate_hz", "gives more than 4095 ticks per frame", p->frame_rate_hz);
  else c->extrapolation_ticks = (uint32_t)per_frame;
  c->blend_ticks = ticks(x, "blend_s", p->blend_s, rate, 32767.0);
  c->overcurrent_ticks = persistence_ticks(x, "overcurrent_s", p->overcurrent_s, rate);
  c->adc_saturation_ticks = persistence_ticks(x, "adc_saturation_s", p->adc_saturation_s, rate);
}

/* The physical checks should leave nothing for the target's own check; if they do, name the reason. */
static void check_on_target(ctx_t* x, const dmc_fw_config* c) {
  const dmc_fw_config_error e = dmc_fw_config_check(c);
  if (e == DMC_FW_CONFIG_OK || x->failed) return;
  x->failed = 1;
  if (x->err && x->len)
    snprintf(x->err, x->len, "configuration rejected by dmc_fw_config_check: %s (%d): %s", dmc_fw_config_error_name(e),
             (int)e, dmc_fw_config_error_description(e));
}

int dmc_fw_config_from_physical(const dmc_fw_physical_config* p, dmc_fw_config* c, char* err, size_t err_len) {
  ctx_t x = {err, err_len, 0};
  memset(c, 0, sizeof *c);
  c->magic = DMC_FW_CONFIG_MAGIC;
  check_rates_and_motor(&x, p);
  if (x.failed) return -1;
  c->joint_id = (uint8_t)p->joint_id;
  c->tick_rate_hz = (int32_t)floor(p->tick_rate_hz + 0.5);
  convert_sensing(&x, p, c);
  convert_motor_and_current_loop(&x, p, c);
  convert_limits(&x, p, c);
  convert_friction_compensation(&x, p, c);
  convert_bus_and_thermal(&x, p, c);
  convert_timing(&x, p, c);
  check_on_target(&x, c);
  return x.failed ? -1 : 0;
}
