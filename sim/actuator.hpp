// Joint actuator model of the co-simulation: brushed-equivalent DC motor with winding inductance, ideal
// gear, Coulomb + viscous gear friction, and the sensors the firmware reads (motor encoder, current ADC,
// bus-voltage ADC). Double precision; integrated per firmware tick (25 us at 40 kHz).
#pragma once

#include "gaussian.hpp"

#include <dmc/model.hpp>

#include <cmath>
#include <cstdint>

namespace dmc::sim {

struct ActuatorParams {
  MotorData motor;                 ///< Kt, R, L, rotor inertia, gear ratio, bus voltage (side file)
  double coulombFriction = 0.0;    ///< Nm at the joint
  double viscousFriction = 0.0;    ///< Nm s/rad at the joint
  double frictionSmoothing = 0.02; ///< rad/s: Coulomb friction is tau_c * tanh(dq / this)
  double encoderCountsPerRev = 4096.0;
  double adcAmpPerCount = 240.0 / 4096.0, adcOffsetCounts = 2048.0, adcMaxCounts = 4095.0;
  double adcNoiseCounts = 0.5;     ///< standard deviation of the current-ADC noise
  double vbusVoltPerCount = 100.0 / 4096.0;
};

class Actuator {
 public:
  Actuator() = default;
  explicit Actuator(const ActuatorParams& p, std::uint64_t seed) : p_(p), noise_(seed) {
    // The 40 kHz loop's constants, once: a division per tick was a tenth of that loop's time.
    invR_ = 1.0 / p.motor.resistance;
    ke_ = p.motor.torque_constant * p.motor.gear_ratio;
    countsPerRad_ = p.motor.gear_ratio / (2.0 * M_PI) * p.encoderCountsPerRev;
    countsPerAmp_ = 1.0 / p.adcAmpPerCount;
    vbusCounts_ = static_cast<std::uint16_t>(std::lround(p.motor.bus_voltage / p.vbusVoltPerCount));
  }

  /// One tick of the electrical dynamics under the bridge output, at joint velocity dq (held over the
  /// tick). Exact solution of L di/dt = v - R i - Ke r dq for constant v and dq.
  void tick(bool enabled, double duty, double dq, double dt) {
    if (dt != decayDt_) {  // the tick is constant: exp once
      decay_ = std::exp(-p_.motor.resistance * dt / p_.motor.inductance);
      decayDt_ = dt;
    }
    const double ke = ke_;      // V per joint rad/s
    const double invR = invR_;  // steady-state current (v - ke dq) / R
    if (enabled) {
      const double v = duty * p_.motor.bus_voltage;
      const double iss = (v - ke * dq) * invR;
      i_ = iss + (i_ - iss) * decay_;
    } else {
      // Bridge off: the current freewheels through the diodes against the bus and stops at zero.
      const double v = i_ > 0 ? -p_.motor.bus_voltage : p_.motor.bus_voltage;
      const double iss = (v - ke * dq) * invR;
      const double next = iss + (i_ - iss) * decay_;
      i_ = (next > 0) == (i_ > 0) ? next : 0.0;
    }
  }

  double current() const { return i_; }
  /// Torque delivered to the joint: Kt r i minus gear friction. `stopLimit` (>= 0, Nm) bounds the friction
  /// by what would just stop the joint within one mechanical step (J |dq| / h): friction applied explicitly
  /// over a step must never reverse the motion, or a light joint chatters numerically.
  double jointTorque(double dq, double stopLimit = INFINITY) const { return motorTorque() - frictionTorque(dq, stopLimit); }
  /// The two parts of jointTorque: Kt r i, and the gear friction (a function of dq alone, so a caller that
  /// holds dq over many ticks evaluates it once).
  double motorTorque() const { return ke_ * i_; }
  double frictionTorque(double dq, double stopLimit = INFINITY) const {
    double friction = p_.coulombFriction * std::tanh(dq / p_.frictionSmoothing) + p_.viscousFriction * dq;
    if (std::abs(friction) > stopLimit) friction = std::copysign(stopLimit, friction);
    return friction;
  }

  /// Sensor samples at joint angle q (the encoder is on the motor shaft).
  std::uint16_t encoder(double q) const {
    // floor(x) in integers: the truncation, one lower below a negative non-integer. std::floor is exact
    // too, but on baseline x86-64 (no SSE4.1) it is a twenty-instruction sequence at every 40 kHz tick.
    const double x = q * countsPerRad_;
    auto counts = static_cast<std::int64_t>(x);
    if (static_cast<double>(counts) > x) --counts;
    return static_cast<std::uint16_t>(counts & 0xFFFF);
  }
  std::uint16_t currentAdc() {
    // Clamped, then rounded half up: the same as rounding first for a clamped value (>= 0), without the
    // libm call std::round costs on baseline x86-64 at every 40 kHz tick. A NaN current reads 0.
    const double adc = p_.adcOffsetCounts + i_ * countsPerAmp_ + p_.adcNoiseCounts * noise_();
    return static_cast<std::uint16_t>(std::min(p_.adcMaxCounts, std::max(0.0, adc)) + 0.5);
  }
  std::uint16_t vbusAdc() const { return vbusCounts_; }
  const ActuatorParams& params() const { return p_; }

 private:
  ActuatorParams p_;
  double i_ = 0.0;
  double decay_ = 1.0, decayDt_ = -1.0;  ///< exp(-R dt / L) for the last tick length
  // Derived once from p_ (the constructor).
  double invR_ = 0.0, ke_ = 0.0;            ///< 1 / R; Kt r (V per joint rad/s, N m per A)
  double countsPerRad_ = 0.0, countsPerAmp_ = 0.0;
  std::uint16_t vbusCounts_ = 0;
  Gaussian noise_;
};

}  // namespace dmc::sim
