/* Host-side construction of a joint controller configuration from physical units (SI). Uses floating point
 * and therefore never runs on the target: boards receive the resulting dmc_fw_config. Every value that
 * does not fit its fixed-point field is an error naming the field; nothing is silently wrapped. */
#ifndef DMC_FW_CONFIG_HOST_H
#define DMC_FW_CONFIG_HOST_H

#include <stddef.h>

#include "joint_controller.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
  int joint_id;
  double tick_rate_hz;          /* current-loop rate, e.g. 40000 */
  double frame_rate_hz;         /* command rate, e.g. 500: sets the extrapolation horizon */
  /* motor, gear, electronics */
  double torque_constant;       /* Kt, Nm/A (= Ke, V s/rad) */
  double gear_ratio;
  double resistance;            /* ohm */
  double inductance;            /* H */
  double encoder_counts_per_rev;/* motor-encoder counts per motor revolution (after quadrature) */
  double adc_amp_per_count;     /* A per current-ADC count */
  double adc_offset_counts;     /* nominal zero-current ADC reading */
  double adc_max_counts;        /* full scale (4095 for 12 bit) */
  double adc_offset_tolerance_counts;
  double adc_calibration_s;
  double vbus_volt_per_count;   /* V per bus-voltage ADC count */
  double vbus_min, vbus_max;    /* V */
  /* current loop */
  double current_bandwidth_hz;  /* PI designed by pole-zero cancellation: Kp = L w, Ki = R w */
  double duty_max;              /* < 1 */
  /* limits */
  double current_max;           /* A, peak reference */
  double current_continuous;    /* A, thermal rating */
  double current_trip;          /* A, measured over-current */
  double overcurrent_s;         /* persistence before the trip */
  double i2t_limit;             /* A^2 s above the continuous rating before derating */
  double i2t_trip;              /* A^2 s before the thermal fault */
  double torque_max;            /* Nm at the joint */
  double q_min, q_max;          /* rad */
  double q_margin;              /* rad */
  double dq_max;                /* rad/s */
  double kp_max, kd_max;        /* A/rad, A/(rad/s) */
  double damp_kd;               /* A/(rad/s) */
  double velocity_cutoff_hz;    /* first-order low-pass on the differentiated angle */
  double encoder_max_speed;     /* joint rad/s above which an encoder step is a jump */
  double adc_saturation_s;
  double watchdog_s;
  double blend_s;               /* bumpless transfer */
  /* gear-friction compensation (0 = off; see dmc_fw_config): set below the identified friction */
  double friction_comp_coulomb; /* Nm at the joint */
  double friction_comp_viscous; /* Nm s/rad */
  double friction_comp_band;    /* rad/s, linear zone of the Coulomb term (> 0 when it is on) */
  double friction_comp_max;     /* Nm, bound on the total feed-forward */
} dmc_fw_physical_config;

/* Sensible defaults for a JAXON-class joint (40 kHz, 500 Hz frames, 12-bit ADCs); the caller sets the
 * motor, gear and limit fields it knows. */
void dmc_fw_physical_defaults(dmc_fw_physical_config* p);

/* 0 on success; otherwise -1 with a message naming the field in err (a configuration that only the
 * target's dmc_fw_config_check() rejects is named by its dmc_fw_config_error). */
int dmc_fw_config_from_physical(const dmc_fw_physical_config* p, dmc_fw_config* out, char* err, size_t err_len);

/* The name of a dmc_fw_config_check() result ("DMC_FW_CONFIG_Q_ORDER") and what that check requires
 * ("q_min < q_max"); "?" for a number that is no code (e.g. one reported by a newer board). */
const char* dmc_fw_config_error_name(dmc_fw_config_error code);
const char* dmc_fw_config_error_description(dmc_fw_config_error code);

/* Fixed-point conversions used by the host side (the whole-body layer and tests), rounding to nearest. */
int dmc_fw_to_q(double value, int frac_bits, int32_t* out); /* 0 ok, -1 out of range or not finite */
double dmc_fw_from_q(int64_t value, int frac_bits);

#ifdef __cplusplus
}
#endif

#endif /* DMC_FW_CONFIG_HOST_H */
