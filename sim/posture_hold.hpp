// The posture controller of the default scenarios, as a whole-body layer.
#pragma once

#include "cosim.hpp"
#include "scenario.hpp"

#include <dmc/crba.hpp>

#include <vector>

namespace dmc::sim {

/// Per actuated joint: P = w^2 J / (Kt r) [A/rad] and D = 2 zeta w J / (Kt r) [A/(rad/s)] for the joint's
/// own inertia J at q0 (mass-matrix diagonal plus the reflected rotor inertia), capped.
inline void postureGains(const Model& m, const VecX& q0, const ControllerSettings& c, std::vector<double>& kp,
                         std::vector<double>& kd) {
  Data d(m);
  crba(m, d, q0);
  const double w = 2.0 * M_PI * c.bandwidthHz;
  kp.clear();
  kd.clear();
  for (Index b = 1; b < m.nbodies; ++b) {
    if (!m.isActuated(b)) continue;
    const MotorData& mo = m.motors[b];
    const double J = d.M(m.idxV[b], m.idxV[b]) + mo.reflectedInertia();
    const double ktr = mo.torque_constant * mo.gear_ratio;
    kp.push_back(std::min(c.kpMax, w * w * J / ktr));
    kd.push_back(std::min(c.kdMax, 2.0 * c.dampingRatio * w * J / ktr));
  }
}

/// Every joint holds the initial posture in one firmware mode (the default scenario's controller).
class PostureHold : public WholeBodyLayer {
 public:
  PostureHold(const Model& m, const VecX& q0, const ControllerSettings& c) : c_(c) {
    postureGains(m, q0, c, kp_, kd_);
    for (Index b = 1; b < m.nbodies; ++b)
      if (m.isActuated(b)) q0_.push_back(q0[m.idxQ[b]]);
  }
  void update(double, const std::vector<dmc_fw_state_frame>&, const SensorReadings&,
              std::vector<dmc_fw_command>& cmd) override {
    for (std::size_t j = 0; j < cmd.size(); ++j) {
      cmd[j] = dmc_fw_command{};
      cmd[j].mode = static_cast<uint8_t>(c_.mode);
      dmc_fw_to_q(q0_[j], 24, &cmd[j].q_ref_q24);
      dmc_fw_to_q(kp_[j], 16, &cmd[j].kp_q16);
      dmc_fw_to_q(kd_[j], 16, &cmd[j].kd_q16);
    }
  }

 private:
  ControllerSettings c_;
  std::vector<double> q0_, kp_, kd_;
};

}  // namespace dmc::sim
