// The whole-body layer of the torque-controlled scenarios: dmc::OnlineSystem (estimation, ZMP, LIPM
// stabilizer, distribution, inverse dynamics) driving every joint in CURRENT_TORQUE mode with low P/D.
// The plan is either a static hold of the initial posture (its contact wrenches distributed once so that
// they balance gravity with the ZMP under the centre of mass) or a time-varying plan (sim/plan.hpp),
// sampled at every whole-body period.
#pragma once

#include "cosim.hpp"
#include "plan.hpp"
#include "posture_hold.hpp"
#include "scenario.hpp"

extern "C" {
#include "dmc_fw/frame_si.h"
}

#include <dmc/compliance_control.hpp>
#include <dmc/online_system.hpp>
#include <dmc/static_plan.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace dmc::sim {

class OnlineLayer : public WholeBodyLayer {
 public:
  OnlineLayer(const Model& m, const VecX& q0, const ControllerSettings& c, const std::vector<std::string>& contacts,
              bool stabilize = true)
      : OnlineLayer(m, q0, c, staticPlan(m, q0, contacts), nullptr, stabilize) {}
  /// Follows `trajectory` (kept by the caller); q0 is its first sample.
  OnlineLayer(const Model& m, const ControllerSettings& c, const PlanTrajectory& trajectory, bool stabilize = true)
      : OnlineLayer(m, trajectory.samples.at(0).q, c, trajectory.samples.at(0), &trajectory, stabilize) {}

  void update(double t, const std::vector<dmc_fw_state_frame>& joints, const SensorReadings& s,
              std::vector<dmc_fw_command>& cmd) override {
    if (traj_) traj_->sampleAt(t, plan_, contactShift_);
    step(joints, s, cmd);
  }

  const OnlineSystem& system() const { return sys_; }
  /// Commands that were not finite (NaN or infinite) since construction, each value counted: such a q_ref
  /// is sent as the joint's last sent one, any other value as 0 (no rate, torque or gain).
  long long conversionFailures() const { return conversionFailures_; }
  /// The plan sample in force (the static plan, or the trajectory's at the last update).
  const PlanSample& plan() const { return plan_; }

 private:
  OnlineLayer(const Model& m, const VecX& q0, const ControllerSettings& c, const PlanSample& first,
              const PlanTrajectory* traj, bool stabilize)
      : plan_(first), sys_(m, config(m, q0, c, stabilize)), traj_(traj), contactShift_(c.contactTimingOffset),
        frictionCompensation_(c.frictionCompensation) {
    sys_.reset(first);  // first.q is q0; a refused sample before any accepted one keeps its supports
    const int na = m.numActuated();
    for (Index b : m.actuated) {
      const double inf = std::numeric_limits<double>::infinity();
      ranges_.push_back({m.lowerPositionLimit[m.idxQ[b]], m.upperPositionLimit[m.idxQ[b]], m.velocityLimit[m.idxV[b]],
                         m.effortLimit[m.idxV[b]], inf});
      lastQRef_.push_back(0);
      toQ(q0[m.idxQ[b]], -inf, inf, 24, lastQRef_.back());  // until a q_ref is sent: the start posture
    }
    meas_.q = VecX::Zero(na);
    meas_.dq = VecX::Zero(na);
    meas_.tau = VecX::Zero(na);
    meas_.forceSensors.assign(m.forceSensors.size(), Vec6::Zero());
  }

  void step(const std::vector<dmc_fw_state_frame>& joints, const SensorReadings& s, std::vector<dmc_fw_command>& cmd) {
    for (std::size_t j = 0; j < joints.size(); ++j) {
      const Eigen::Index i = static_cast<Eigen::Index>(j);
      const dmc_fw_state_si si = dmc_fw_state_to_si(&joints[j]);
      meas_.q[i] = si.q;
      meas_.dq[i] = si.dq;
      meas_.tau[i] = si.tau;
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
      if (frictionCompensation_) cmd[j].flags = DMC_FW_FLAG_FRICTION_COMP;
      // Values beyond the joint's range (position, velocity and effort limits) saturate there before the
      // conversion (the firmware bounds them again); a non-finite one is counted and never sent as 0 rad.
      const Range& r = ranges_[j];
      if (toQ(out[j].qRef, r.qLo, r.qHi, 24, cmd[j].q_ref_q24)) lastQRef_[j] = cmd[j].q_ref_q24;
      else cmd[j].q_ref_q24 = lastQRef_[j];
      toQ(out[j].dqRef, -r.dqMax, r.dqMax, 16, cmd[j].dq_ref_q16);
      toQ(out[j].tauRef, -r.tauMax, r.tauMax, 16, cmd[j].tau_ref_q16);
      toQ(out[j].kp, -r.any, r.any, 16, cmd[j].kp_q16);
      toQ(out[j].kd, -r.any, r.any, 16, cmd[j].kd_q16);
    }
  }

  bool toQ(double value, double lo, double hi, int fracBits, int32_t& out) {
    if (saturatedToQ(value, lo, hi, fracBits, out)) return true;
    ++conversionFailures_;
    return false;
  }

  static OnlineSystemConfig config(const Model& m, const VecX& q0, const ControllerSettings& c, bool stabilize) {
    OnlineSystemConfig o;
    o.stabilize = stabilize;
    o.friction = c.friction;
    o.fzMin = c.fzMin;
    o.estimator = c.estimator;
    o.usePlanAsPrior = c.estimatorPlanPrior;
    o.gyroDerivativeStages = c.gyroDerivativeStages;
    o.gyroDerivativeCutoffHz = c.gyroDerivativeCutoffHz;
    o.detection = c.detection;
    o.comOffset = c.comOffset;
    for (const auto& n : c.zmpHeightContacts) o.zmpHeightContacts.push_back(static_cast<int>(m.contactId(n)));
    postureGains(m, q0, c, o.kp, o.kd);
    return o;
  }
  /// An actuated joint's command bounds: position (rad or m), |rate|, |effort|; `any` unbounded (gains).
  struct Range {
    double qLo, qHi, dqMax, tauMax, any;
  };
  PlanSample plan_;
  OnlineSystem sys_;
  const PlanTrajectory* traj_;
  double contactShift_;
  Measurement meas_;
  bool frictionCompensation_;
  std::vector<Range> ranges_;        ///< actuated order
  std::vector<int32_t> lastQRef_;    ///< the last q_ref sent per joint (Q24)
  long long conversionFailures_ = 0;
};

}  // namespace dmc::sim

namespace dmc::sim {

/// The compliance-control baseline (paper section II-A): every joint stiff in POSITION mode, and each
/// sensed contact of the plan displaced at the whole-body rate by a damping law on its force error (the
/// plan's wrench against the F/T reading), turned into joint references by damped least squares.
class ComplianceLayer : public WholeBodyLayer {
 public:
  ComplianceLayer(const Model& m, const VecX& q0, const ControllerSettings& c, const std::vector<std::string>& contacts,
                  const DampingControlConfig& dcc = {})
      : m_(m), q0_(q0), qref_(q0), plan_(staticPlan(m, q0, contacts)), d_(m) {
    postureGains(m, q0, c, kp_, kd_);
    forwardKinematics(m, d_, q0);
    updateFramePlacements(m, d_);
    for (std::size_t k = 0; k < m.contacts.size(); ++k) {
      bool free = false;
      for (const auto& n : c.freeContacts) free = free || n == m.contacts[k].name;
      if (!m.contacts[k].sensed() || !(plan_.contacts[k].inContact || free)) continue;
      // A free contact (one that may be hit) is held at zero force: it yields to whatever pushes it.
      const SE3& X = d_.oMf[m.contacts[k].frame];
      ee_.push_back({static_cast<int>(k), DampingControl(dcc), EndEffectorOffset(m, m.contacts[k].frame),
                     plan_.contacts[k].inContact ? Vec3(X.R * plan_.contacts[k].wrench.head<3>()) : Vec3::Zero()});
    }
  }

  void update(double, const std::vector<dmc_fw_state_frame>&, const SensorReadings& s,
              std::vector<dmc_fw_command>& cmd) override {
    // Sensor forces in world axes, at the commanded posture q0 (the arms are stiff: close to the actual
    // one); d_ holds q0's placements from the constructor.
    qref_ = q0_;
    for (auto& e : ee_) {
      const ContactSurface& c = m_.contacts[e.contact];
      const SE3& S = d_.oMf[m_.forceSensors[c.sensor].frame];
      const Vec3 f = S.R * s.forceSensors[c.sensor].head<3>();
      e.offset.apply(qref_, e.damping.update(f, e.forceRef));
    }
    std::size_t j = 0;
    for (Index b = 1; b < m_.nbodies; ++b) {
      if (!m_.isActuated(b)) continue;
      cmd[j] = dmc_fw_command{};
      cmd[j].mode = DMC_FW_MODE_POSITION;
      // A non-finite reference (a NaN force reading through the damping law) holds the posture, never 0 rad.
      const double inf = std::numeric_limits<double>::infinity();
      if (!saturatedToQ(qref_[m_.idxQ[b]], -inf, inf, 24, cmd[j].q_ref_q24))
        saturatedToQ(q0_[m_.idxQ[b]], -inf, inf, 24, cmd[j].q_ref_q24);
      saturatedToQ(kp_[j], -inf, inf, 16, cmd[j].kp_q16);
      saturatedToQ(kd_[j], -inf, inf, 16, cmd[j].kd_q16);
      ++j;
    }
  }

  const PlanSample& plan() const { return plan_; }
  /// The displacement of each controlled end effector (world, m), in contact order.
  Vec3 displacement(std::size_t i) const { return ee_.at(i).damping.displacement(); }
  std::size_t numEndEffectors() const { return ee_.size(); }

 private:
  struct EndEffector {
    int contact;
    DampingControl damping;
    EndEffectorOffset offset;
    Vec3 forceRef;  ///< world
  };
  const Model& m_;
  VecX q0_, qref_;
  PlanSample plan_;
  Data d_;
  std::vector<double> kp_, kd_;
  std::vector<EndEffector> ee_;
};

}  // namespace dmc::sim
