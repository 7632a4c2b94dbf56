// The posture controller of the default scenarios, as a whole-body layer.
#pragma once

#include "cosim.hpp"
#include "scenario.hpp"

#include <dmc/crba.hpp>

#include <limits>
#include <string>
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
  /// The commands are made once, here: a posture or gain that is not finite is a ConfigError (a zeroed
  /// field would command 0 rad), one beyond Q's range saturates one count inside it (saturatedToQ).
  PostureHold(const Model& m, const VecX& q0, const ControllerSettings& c) {
    std::vector<double> kp, kd;
    postureGains(m, q0, c, kp, kd);
    const double inf = std::numeric_limits<double>::infinity();
    for (Index b = 1; b < m.nbodies; ++b) {
      if (!m.isActuated(b)) continue;
      const std::size_t j = cmd_.size();
      dmc_fw_command k{};
      k.mode = static_cast<uint8_t>(c.mode);
      if (!saturatedToQ(q0[m.idxQ[b]], -inf, inf, 24, k.q_ref_q24) || !saturatedToQ(kp[j], -inf, inf, 16, k.kp_q16) ||
          !saturatedToQ(kd[j], -inf, inf, 16, k.kd_q16))
        throw ConfigError("posture hold: joint '" + m.jointNames[b] + "': its posture angle or gains are not finite");
      cmd_.push_back(k);
    }
  }
  void update(double, const std::vector<dmc_fw_state_frame>&, const SensorReadings&,
              std::vector<dmc_fw_command>& cmd) override {
    for (std::size_t j = 0; j < cmd.size(); ++j) cmd[j] = cmd_.at(j);
  }

 private:
  std::vector<dmc_fw_command> cmd_;  ///< actuated order
};

}  // namespace dmc::sim
