// The whole-body layer of the torque-controlled scenarios: dmc::OnlineSystem (estimation, ZMP, LIPM
// stabilizer, distribution, inverse dynamics) driving every joint in CURRENT_TORQUE mode with low P/D.
// The plan is a static hold of the initial posture, its contact wrenches distributed once so that they
// balance gravity with the ZMP under the centre of mass.
#pragma once

#include "cosim.hpp"
#include "posture_hold.hpp"
#include "scenario.hpp"

#include <dmc/online_system.hpp>
#include <dmc/static_plan.hpp>

#include <string>
#include <vector>

namespace dmc::sim {

class OnlineLayer : public WholeBodyLayer {
 public:
  OnlineLayer(const Model& m, const VecX& q0, const ControllerSettings& c, const std::vector<std::string>& contacts,
              bool stabilize = true)
      : m_(m), plan_(staticPlan(m, q0, contacts)), sys_(m, config(m, q0, c, stabilize)) {
    sys_.reset(q0);
    const int na = m.numActuated();
    meas_.q = VecX::Zero(na);
    meas_.dq = VecX::Zero(na);
    meas_.tau = VecX::Zero(na);
    meas_.forceSensors.assign(m.forceSensors.size(), Vec6::Zero());
  }

  void update(double, const std::vector<dmc_fw_state_frame>& joints, const SensorReadings& s,
              std::vector<dmc_fw_command>& cmd) override {
    for (std::size_t j = 0; j < joints.size(); ++j) {
      const Eigen::Index i = static_cast<Eigen::Index>(j);
      meas_.q[i] = joints[j].q_q24 / 16777216.0;
      meas_.dq[i] = joints[j].dq_q16 / 65536.0;
      meas_.tau[i] = joints[j].tau_q16 / 65536.0;
    }
    for (std::size_t k = 0; k < s.forceSensors.size(); ++k) meas_.forceSensors[k] = s.forceSensors[k];
    if (!s.imus.empty()) {
      meas_.accel = s.imus[0].accel;
      meas_.gyro = s.imus[0].gyro;
    }
    const auto& out = sys_.step(plan_, meas_);
    for (std::size_t j = 0; j < cmd.size(); ++j) {
      cmd[j] = dmc_fw_command{};
      cmd[j].mode = DMC_FW_MODE_CURRENT_TORQUE;
      // Out-of-range values saturate in the conversion; the firmware bounds them again.
      dmc_fw_to_q(out[j].qRef, 24, &cmd[j].q_ref_q24);
      dmc_fw_to_q(out[j].dqRef, 16, &cmd[j].dq_ref_q16);
      dmc_fw_to_q(out[j].tauRef, 16, &cmd[j].tau_ref_q16);
      dmc_fw_to_q(out[j].kp, 16, &cmd[j].kp_q16);
      dmc_fw_to_q(out[j].kd, 16, &cmd[j].kd_q16);
    }
  }

  const OnlineSystem& system() const { return sys_; }
  const PlanSample& plan() const { return plan_; }

 private:
  static OnlineSystemConfig config(const Model& m, const VecX& q0, const ControllerSettings& c, bool stabilize) {
    OnlineSystemConfig o;
    o.stabilize = stabilize;
    postureGains(m, q0, c, o.kp, o.kd);
    return o;
  }
  const Model& m_;
  PlanSample plan_;
  OnlineSystem sys_;
  Measurement meas_;
};

}  // namespace dmc::sim
