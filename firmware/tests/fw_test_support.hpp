// Shared helpers for the firmware host tests: configurations, unit conversions and a double-precision
// DC motor + gear + load plant that closes the loop through the controller's real inputs and outputs.
#pragma once

extern "C" {
#include "dmc_fw/config_host.h"
#include "dmc_fw/fixed.h"
#include "dmc_fw/frame_si.h"
#include "dmc_fw/protocol.h"
}

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <cstdint>
#include <algorithm>
#include <functional>
#include <random>
#include <string>

namespace fwtest {

inline double q24(int64_t v) { return dmc_fw_from_q(v, 24); }
inline double q16(int64_t v) { return dmc_fw_from_q(v, 16); }
inline int32_t toQ(double v, int frac) {
  int32_t out = 0;
  EXPECT_EQ(dmc_fw_to_q(v, frac, &out), 0) << v;
  return out;
}

/// A JAXON hip-pitch-like joint: gear 240, 492 Nm.
inline dmc_fw_physical_config hipPitch() {
  dmc_fw_physical_config p;
  dmc_fw_physical_defaults(&p);
  p.gear_ratio = 240.0;
  p.torque_max = 492.0;
  p.current_max = 100.0;  // 492 / (0.0205 * 240)
  p.current_trip = 110.0;
  p.current_continuous = 20.0;
  p.adc_amp_per_count = 240.0 / 4096.0;  // +-120 A range
  p.i2t_limit = 2000.0;
  p.i2t_trip = 4000.0;
  p.q_min = -2.4;
  p.q_max = 0.8;
  return p;
}

inline dmc_fw_config makeConfig(const dmc_fw_physical_config& p) {
  dmc_fw_config c;
  char err[256] = {0};
  const int rc = dmc_fw_config_from_physical(&p, &c, err, sizeof err);
  EXPECT_EQ(rc, 0) << err;
  return c;
}

/// The joint law's current reference before the current limit, in double precision from the physical
/// configuration: the (extrapolated) position reference qExt clamped to [q_min, q_max], where the outward
/// part of the velocity reference is dropped (at or beyond q_max no dq_ref > 0, at or below q_min no
/// dq_ref < 0), then ff + kp (q_ref - q) + kd (dq_ref - dq); ff is the torque feed-forward in A.
inline double lawCurrent(const dmc_fw_physical_config& p, double qExt, double dqRef, double q, double dq, double kp,
                         double kd, double ff = 0.0) {
  double qRef = qExt;
  if (qExt >= p.q_max) {
    qRef = p.q_max;
    dqRef = std::min(dqRef, 0.0);
  } else if (qExt <= p.q_min) {
    qRef = p.q_min;
    dqRef = std::max(dqRef, 0.0);
  }
  return ff + kp * (qRef - q) + kd * (dqRef - dq);
}

/// A command frame from raw fixed-point fields (for values the SI helper cannot express).
inline std::vector<uint8_t> rawCommandFrame(const dmc_fw_command& c, uint8_t joint = 0) {
  std::vector<uint8_t> b(DMC_FW_COMMAND_FRAME_SIZE);
  EXPECT_EQ(dmc_fw_encode_command(&c, joint, b.data(), b.size()), b.size());
  return b;
}

inline std::vector<uint8_t> commandFrame(uint16_t seq, uint8_t mode, double q, double dq, double tau, double kp,
                                         double kd, uint8_t joint = 0, uint8_t flags = 0) {
  dmc_fw_command c{seq, mode, flags, toQ(q, 24), toQ(dq, 16), toQ(tau, 16), toQ(kp, 16), toQ(kd, 16)};
  std::vector<uint8_t> b(DMC_FW_COMMAND_FRAME_SIZE);
  EXPECT_EQ(dmc_fw_encode_command(&c, joint, b.data(), b.size()), b.size());
  return b;
}

/// DC motor with electrical dynamics, ideal gear, rotor inertia reflected, Coulomb + viscous friction and
/// an optional external torque on the joint. Integrated with RK4 in substeps of each 25 us tick.
struct Plant {
  // motor / gear (JAXON-class)
  double kt = 0.0205, r = 240.0, R = 0.2, L = 5e-5, Jrotor = 7e-6;
  double Jload = 0.5;           // kg m^2 at the joint (link + whatever it drives)
  double viscous = 0.5;         // Nm s/rad at the joint
  double coulomb = 0.0;         // Nm at the joint
  double vbus = 80.0;
  double cpr = 4096.0;          // motor encoder counts per motor rev
  double adcAmpPerCount = 240.0 / 4096.0, adcOffset = 2048.0, vbusVoltPerCount = 100.0 / 4096.0;
  double noiseCounts = 0.0;     // current-ADC noise, standard deviation in counts
  std::function<double(double t, double q, double dq)> externalTorque;  // on the joint
  // state
  double i = 0.0, q = 0.0, dq = 0.0, t = 0.0;
  std::mt19937_64 rng{7};

  double inertia() const { return Jload + r * r * Jrotor; }
  /// Joint torque delivered by the motor through the gear.
  double motorTorque() const { return kt * r * i; }

  dmc_fw_inputs sample() {
    std::normal_distribution<double> n(0.0, 1.0);
    dmc_fw_inputs in;
    const double adc = std::round(adcOffset + i / adcAmpPerCount + noiseCounts * n(rng));
    in.adc_current = static_cast<uint16_t>(std::min(4095.0, std::max(0.0, adc)));
    in.adc_vbus = static_cast<uint16_t>(std::round(vbus / vbusVoltPerCount));
    const double counts = std::floor(q * r / (2.0 * M_PI) * cpr);
    in.encoder = static_cast<uint16_t>(static_cast<int64_t>(counts) & 0xFFFF);
    return in;
  }

  /// Advance one controller period with the bridge output held.
  void step(const dmc_fw_outputs& out, double dt, int substeps = 10) {
    const double volts = out.pwm_enable ? dmc_fw_duty_to_si(out.duty_q15) * vbus : 0.0;
    const double h = dt / substeps;
    for (int k = 0; k < substeps; ++k) {
      auto f = [&](double ii, double qq, double ww, double tt, double& di, double& dqq, double& dw) {
        // Bridge off: no current path (the freewheel diodes are ignored; current decays through them fast).
        di = out.pwm_enable ? (volts - R * ii - kt * r * ww) / L : -ii / 1e-5;
        double tauExt = externalTorque ? externalTorque(tt, qq, ww) : 0.0;
        double fric = viscous * ww + (ww > 1e-6 ? coulomb : (ww < -1e-6 ? -coulomb : 0.0));
        dqq = ww;
        dw = (kt * r * ii - fric + tauExt) / inertia();
      };
      double k1i, k1q, k1w, k2i, k2q, k2w, k3i, k3q, k3w, k4i, k4q, k4w;
      f(i, q, dq, t, k1i, k1q, k1w);
      f(i + h / 2 * k1i, q + h / 2 * k1q, dq + h / 2 * k1w, t + h / 2, k2i, k2q, k2w);
      f(i + h / 2 * k2i, q + h / 2 * k2q, dq + h / 2 * k2w, t + h / 2, k3i, k3q, k3w);
      f(i + h * k3i, q + h * k3q, dq + h * k3w, t + h, k4i, k4q, k4w);
      i += h / 6 * (k1i + 2 * k2i + 2 * k3i + k4i);
      q += h / 6 * (k1q + 2 * k2q + 2 * k3q + k4q);
      dq += h / 6 * (k1w + 2 * k2w + 2 * k3w + k4w);
      t += h;
    }
  }
};

/// Controller + plant, ticking together; commands are sent every `frameTicks`.
struct Loop {
  dmc_fw_config cfg;
  dmc_fw_state st;
  dmc_fw_outputs out{};
  Plant plant;
  uint16_t seq = 1;
  explicit Loop(const dmc_fw_config& c, double q0 = 0.0) : cfg(c) {
    plant.q = q0;
    const dmc_fw_inputs in = plant.sample();
    dmc_fw_init(&st, &cfg, in.encoder, toQ(q0, 24));  // absolute angle now + the raw counter now
  }
  double dt() const { return 1.0 / cfg.tick_rate_hz; }
  void tick() {
    const dmc_fw_inputs in = plant.sample();
    dmc_fw_tick(&st, &cfg, &in, &out);
    plant.step(out, dt());
  }
  void run(double seconds, const std::function<void()>& perTick = {}) {
    const int n = static_cast<int>(std::round(seconds / dt()));
    for (int k = 0; k < n; ++k) {
      tick();
      if (perTick) perTick();
    }
  }
  dmc_fw_rx_result send(uint8_t mode, double q, double dq, double tau, double kp, double kd, uint8_t flags = 0) {
    const auto f = commandFrame(seq++, mode, q, dq, tau, kp, kd, cfg.joint_id, flags);
    return dmc_fw_receive(&st, &cfg, f.data(), f.size());
  }
  void calibrate() { run(static_cast<double>(cfg.adc_calibration_ticks + 1) * dt()); }
};

}  // namespace fwtest
