// PreparedRun (sim/simulation.hpp): a run's inputs read and checked before its first step.
#include "simulation.hpp"

#include "plan.hpp"
#include "posture.hpp"

#include <dmc/errors.hpp>
#include <dmc/forward_kinematics.hpp>

#include <algorithm>
#include <cmath>

namespace dmc::sim {
namespace {

/// controller.contacts, zmp_height_contacts and free_contacts name contacts of the robot (free ones
/// sensed); scene.sensor_planes name its force sensors.
void checkNames(const Model& model, const Scenario& s) {
  const std::pair<const std::vector<std::string>*, const char*> lists[] = {
      {&s.controller.contacts, "contacts"}, {&s.controller.zmpHeightContacts, "zmp_height_contacts"},
      {&s.controller.freeContacts, "free_contacts"}};
  for (const auto& [list, key] : lists)
    for (std::size_t i = 0; i < list->size(); ++i) {
      const std::string where = s.path + ": controller." + key + "[" + std::to_string(i) + "]: ";
      const Index c = model.find(Model::NameKind::Contact, (*list)[i]);
      if (c == kInvalidIndex) throw ConfigError(where + "the robot has no contact '" + (*list)[i] + "'");
      if (list == &s.controller.freeContacts && !model.contacts[static_cast<std::size_t>(c)].sensed())
        throw ConfigError(where + "'" + (*list)[i] + "' has no force sensor");
      // A repeat would count the contact twice (the static plan's weight shares, the ZMP plane's mean).
      for (std::size_t j = 0; j < i; ++j)
        if ((*list)[j] == (*list)[i])
          throw ConfigError(where + "'" + (*list)[i] + "' is named twice (also at [" + std::to_string(j) + "])");
    }
  for (std::size_t i = 0; i < s.scene.sensorPlanes.size(); ++i) {
    if (!model.has(Model::NameKind::ForceSensor, s.scene.sensorPlanes[i].sensor))
      throw ConfigError(s.path + ": scene.sensor_planes[" + std::to_string(i) + "].sensor: the robot has no force sensor '" +
                        s.scene.sensorPlanes[i].sensor + "'");
  }
  const std::vector<std::string> unknown = unknownPlantErrorNames(model, s.cosim.errors);
  if (!unknown.empty()) throw ConfigError(s.path + ": " + unknown.front());
}

}  // namespace

VecX initialConfiguration(const Model& m, const Scenario& s) {
  const Index posture = m.find(Model::NameKind::Posture, s.initialPosture);
  if (posture == kInvalidIndex)
    throw ConfigError(s.path + ": initial_posture: the robot's side file has no posture '" + s.initialPosture +
                      "' (under postures:)");
  VecX q = sittingConfiguration(m, m.postures[static_cast<std::size_t>(posture)], s.scene.table);
  for (const auto& [joint, angle] : s.initialJoints) {
    const std::string where = s.path + ": initial_joints." + joint + ": ";
    const Index b = m.find(Model::NameKind::Joint, joint);
    if (b == kInvalidIndex || !m.isActuated(b)) throw ConfigError(where + "the robot has no one-degree-of-freedom joint of that name");
    const Index iq = m.idxQ[b];
    if (!std::isfinite(angle) || angle < m.lowerPositionLimit[iq] || angle > m.upperPositionLimit[iq])
      throw ConfigError(where + std::to_string(angle) + " rad is outside the joint's range [" +
                        std::to_string(m.lowerPositionLimit[iq]) + ", " + std::to_string(m.upperPositionLimit[iq]) + "]");
    q[iq] = angle;
  }
  return q;
}

Scenario resolvePendulumAims(const Model& m, const Scenario& s, const VecX& q0) {
  Scenario r = s;
  Data d(m);
  forwardKinematics(m, d, q0);
  updateFramePlacements(m, d);
  for (std::size_t k = 0; k < r.scene.pendulums.size() && k < r.pendulumAim.size(); ++k) {
    if (r.pendulumAim[k].empty()) continue;
    const std::string where = s.path + ": bodies[" + std::to_string(k) + "].aim: ";
    const Index sensor = m.findForceSensor(r.pendulumAim[k]);
    if (sensor == kInvalidIndex) throw ConfigError(where + "the robot has no force sensor '" + r.pendulumAim[k] + "'");
    Vec3 outward(0, 0, -1);  // the sensor plane's outward normal, sensor axes
    for (const SensorPlane& sp : r.scene.sensorPlanes)
      if (sp.sensor == r.pendulumAim[k]) outward = sp.outward.normalized();
    const SE3& X = d.oMf[m.forceSensors[sensor].frame];
    const Vec3 n = X.R * outward;
    // The mass meets the plane moving horizontally: the plane must face (nearly) sideways.
    const Vec3 nh(n.x(), n.y(), 0.0);
    if (nh.norm() < std::cos(M_PI / 18))
      throw ConfigError(where + "the sensor plane faces " + std::to_string(std::asin(std::min(1.0, std::abs(n.z()))) * 180 / M_PI) +
                        " degrees off the horizontal at the initial posture (at most 10 for a pendulum strike)");
    PendulumParams& p = r.scene.pendulums[k];
    const Vec3 nu = nh.normalized();
    p.pivot = X.p + p.radius * nu + Vec3(0, 0, p.length);
    p.axis = nu.cross(Vec3::UnitZ());  // a positive release angle puts the mass on the outward side
    r.pendulumAim[k].clear();
  }
  return r;
}

PreparedRun prepareRun(const Robot& robot, const Scenario& s, const PlanTrajectory* plan, const PlanReport& planReport) {
  const Model& model = robot.model;
  checkNames(model, s);
  PreparedRun r;
  r.robot = &robot;
  // A time-varying plan: given, from keyframes (from the initial posture) or a plan file (which then sets it).
  r.planned = plan || !s.planKeyframes.empty() || !s.planFile.empty();
  if (r.planned && s.controller.mode != DMC_FW_MODE_CURRENT_TORQUE)
    throw ConfigError(s.path + ": plan: a plan needs controller.mode torque (the online system)");
  if (plan) {
    r.plan = *plan;
    r.planReport = planReport;
  } else if (!s.planKeyframes.empty()) {
    r.motion = loadKeyframeMotion(s.planKeyframes);
    r.motionQ0 = initialConfiguration(model, s);
    r.plan = planFromKeyframes(model, *r.motion, r.motionQ0, &r.planReport);
  } else if (!s.planFile.empty()) {
    r.plan = readPlanCsv(model, s.planFile);
  }
  r.q0 = r.planned ? VecX(r.plan.samples.at(0).q) : initialConfiguration(model, s);
  r.scenario = resolvePendulumAims(model, s, r.q0);
  // The plant errors' budget drawn into explicit values: the run folder's scenario.yaml re-runs this plant.
  r.scenario.cosim.errors = drawPlantErrors(model, s.cosim.errors, s.seed, s.path);
  return r;
}

}  // namespace dmc::sim
