#include "simulation.hpp"

#include "cycle_feedback.hpp"
#include "online_layer.hpp"
#include "posture_hold.hpp"

#include <dmc/errors.hpp>
#include <dmc/forward_kinematics.hpp>

#include <cmath>

namespace dmc::sim {
namespace {

/// The controller layer the scenario names, and the online system's if it is one.
std::unique_ptr<WholeBodyLayer> controllerLayer(const PreparedRun& run, const OnlineLayer*& online) {
  const Model& model = run.robot->model;
  const ControllerSettings& c = run.scenario.controller;
  online = nullptr;
  if (run.motion && c.cycleFeedbackGain > 0.0) {
    auto f = std::make_unique<CycleFeedbackLayer>(model, c, *run.motion, run.motionQ0, run.plan, c.cycleFeedbackGain,
                                                  c.cycleFeedbackOdometry);
    online = &f->online();
    return f;
  }
  if (run.planned || c.mode == DMC_FW_MODE_CURRENT_TORQUE) {
    auto o = run.planned ? std::make_unique<OnlineLayer>(model, c, run.plan, c.stabilizer)
                         : std::make_unique<OnlineLayer>(model, run.q0, c, c.contacts, c.stabilizer);
    online = o.get();
    return o;
  }
  if (c.compliance) return std::make_unique<ComplianceLayer>(model, run.q0, c, c.contacts);
  return std::make_unique<PostureHold>(model, run.q0, c);
}

MetricsOptions withPeaks(MetricsOptions o, const Scenario& s) {
  // Impact runs: every force sensor's peak at every mechanical step.
  o.sensorPeaks = !s.scene.pendulums.empty();
  return o;
}

/// Every initial posture rests on the table (sim/posture.cpp places it on the believed top). The robot is
/// set down on the real one: the plant starts raised by the table's height error (plant_errors
/// table_offset_m), the controller from the believed pose. Starting inside (or above) the real top would
/// be an impact at t = 0 that no robot meets -- 12 kN at 8 mm -- not the belief error being tested.
VecX plantStart(const Model& m, const Scenario& s, const VecX& q0) {
  VecX q = q0;
  if (m.hasFreeFlyer() && s.scene.table.enabled) q[2] += s.cosim.errors.tableOffset.z();
  return q;
}

}  // namespace

Simulation::Simulation(const PreparedRun& run, const MetricsOptions& metrics, bool stopOnFall)
    : run_(run), m_(run.robot->model), cs_(m_, run.robot->urdf, run.scenario.scene, run.scenario.cosim),
      layer_(controllerLayer(run, online_)),
      metrics_(m_, cs_.jointBodies(), online_ != nullptr, withPeaks(metrics, run.scenario)), tap_(*this), d_(m_),
      stopOnFall_(stopOnFall) {
  const Scenario& s = run.scenario;
  cs_.reset(plantStart(m_, s, run.q0), VecX::Zero(m_.nv));
  // In double first: a duration beyond long's range (1e300) made llround's result undefined, and a run
  // shorter than one step would end with an empty log and a "did not fall".
  const double steps = std::round(s.duration * s.cosim.tickRate / s.cosim.ticksPerMechanicalStep);
  if (!(steps >= 1.0) || steps > 1e10)
    throw ConfigError("duration: " + std::to_string(s.duration) + " s is " + std::to_string(steps) +
                      " mechanical steps of " + std::to_string(s.cosim.ticksPerMechanicalStep / s.cosim.tickRate) +
                      " s: a run needs 1 to 1e10 of them");
  steps_ = static_cast<long>(steps);
}

Simulation::~Simulation() = default;

void Simulation::Tap::update(double t, const std::vector<dmc_fw_state_frame>& joints, const SensorReadings& seen,
                             std::vector<dmc_fw_command>& commands) {
  s_.layer_->update(t, joints, seen, commands);
  // The truth at the frame instant, its forward kinematics once for every reader.
  StageScope truth(s_.cs_.profile(), StepProfile::Truth);
  Plant& p = s_.cs_.plant();
  p.getState(s_.q_, s_.v_);
  forwardKinematics(s_.m_, s_.d_, s_.q_);
  updateFramePlacements(s_.m_, s_.d_);
  const Frame f{t, joints, seen, s_.q_, s_.v_, s_.d_, p.contacts(), s_.cs_.appliedTorques(), s_.online_};
  s_.metrics_.frame(f);
  if (s_.observer_) {
    StageScope log(s_.cs_.profile(), StepProfile::Log);
    s_.observer_->frame(f);
  }
}

void Simulation::step() {
  if (finished()) return;
  cs_.step(tap_);
  {
    // The new state's velocities: realized here for the fall check, reused by the next step's first stage.
    StageScope kinematics(cs_.profile(), StepProfile::Kinematics);
    cs_.plant().getState(q_, v_);
  }
  StageScope truth(cs_.profile(), StepProfile::Truth);
  if (metrics_.options().sensorPeaks) metrics_.mechanicalStep(cs_.plant().forceSensorWrenches());
  // Fell: the pelvis dropped 15 cm or tilted more than 45 degrees.
  const Quat Q(q_[6], q_[3], q_[4], q_[5]);
  if (q_[2] < run_.q0[2] - 0.15 || (Q.normalized().toRotationMatrix().col(2).z() < std::cos(M_PI / 4))) fell_ = true;
  ++done_;
  stopped_ = fell_ && stopOnFall_;
}

RunOutcome Simulation::outcome() const {
  RunOutcome r;
  r.duration = stopped_ ? cs_.time() : run_.scenario.duration;  // what was simulated
  r.fell = fell_;
  VecX q, v;
  cs_.plant().getState(q, v);
  r.achievedRootDx = q[0] - run_.q0[0];
  if (run_.planned) {
    // Distances in the world: the root's lateral motion, planned (the plan's last sample minus its first)
    // and achieved (the true root at the end of the run minus at its start).
    r.plannedRootDy = run_.plan.samples.back().q[1] - run_.plan.samples.front().q[1];
    r.achievedRootDy = q[1] - run_.q0[1];
    r.plannedTorqueRatioMax = run_.planReport.torqueRatioMax;
  }
  r.framesRejected = cs_.framesRejected();
  for (std::size_t j = 0; j < cs_.firmware().size(); ++j) {
    const unsigned f = cs_.firmware()[j].faults;
    r.faults |= f;
    if (f) r.faultedJoints.emplace_back(m_.jointNames[cs_.jointBodies()[j]], f);
  }
  return r;
}

}  // namespace dmc::sim
