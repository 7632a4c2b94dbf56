#include "plant_errors.hpp"

#include <dmc/errors.hpp>

#include <cmath>
#include <random>

namespace dmc::sim {
namespace {

template <class T>
const T* entryOf(const std::vector<T>& list, const std::string T::*key, const std::string& name) {
  for (const T& e : list)
    if (e.*key == name) return &e;
  return nullptr;
}

template <class T>
T& entryFor(std::vector<T>& list, std::string T::*key, const std::string& name) {
  for (T& e : list)
    if (e.*key == name) return e;
  T e;
  e.*key = name;
  list.push_back(e);
  return list.back();
}

/// Uniform in [-bound, bound) from the generator's top 53 bits (std::uniform_real_distribution is not the
/// same on every standard library; a seed must give the same plant everywhere).
class Draw {
 public:
  explicit Draw(std::uint64_t seed) : rng_(seed ^ 0x9e3779b97f4a7c15ULL) {}
  double operator()(double bound) {
    const double u = static_cast<double>(rng_() >> 11) * 0x1.0p-53;
    return bound * (2.0 * u - 1.0);
  }
  Vec3 vec3(double bound) {
    const double x = (*this)(bound), y = (*this)(bound), z = (*this)(bound);  // sequenced: fixed order
    return {x, y, z};
  }

 private:
  std::mt19937_64 rng_;
};

void drawLinks(const Model& m, const ErrorBudget& b, Draw& draw, PlantErrors& e) {
  if (b.massScale == 0 && b.comOffset == 0 && b.inertiaScale == 0) return;
  for (const Frame& f : m.frames) {
    if (f.type != FrameType::Link) continue;
    LinkError& l = entryFor(e.links, &LinkError::link, f.name);
    l.massScale *= 1.0 + draw(b.massScale);
    l.comOffset += draw.vec3(b.comOffset);
    l.inertiaScale *= 1.0 + draw(b.inertiaScale);
  }
}

void drawJoints(const Model& m, const ErrorBudget& b, Draw& draw, PlantErrors& e) {
  if (b.jointOffset == 0 && b.frictionScale == 0) return;
  for (const Index body : m.actuated) {
    JointError& j = entryFor(e.joints, &JointError::joint, m.jointNames[body]);
    j.zeroOffset += draw(b.jointOffset);
    j.frictionScale *= 1.0 + draw(b.frictionScale);
  }
}

void drawSensors(const Model& m, const ErrorBudget& b, Draw& draw, PlantErrors& e) {
  if (b.ftGain != 0)
    for (const ForceSensor& s : m.forceSensors) {
      ForceSensorError& f = entryFor(e.forceSensors, &ForceSensorError::sensor, s.name);
      for (int i = 0; i < 6; ++i) f.gain[i] *= 1.0 + draw(b.ftGain);
    }
  if (b.imuTilt != 0)
    for (const Imu& u : m.imus) entryFor(e.imus, &ImuError::imu, u.name).tilt += draw.vec3(b.imuTilt);
}

}  // namespace

LinkError PlantErrors::linkError(const std::string& link) const {
  const LinkError* own = entryOf(links, &LinkError::link, link);
  LinkError l = own ? *own : LinkError{link};
  l.massScale *= massScale;
  return l;
}

JointError PlantErrors::jointError(const std::string& joint) const {
  const JointError* own = entryOf(joints, &JointError::joint, joint);
  JointError j = own ? *own : JointError{joint};
  j.frictionScale *= frictionScale;
  if (!j.elastic()) {
    j.stiffness = jointStiffness;
    j.damping = jointDamping;
  }
  return j;
}

Vec6 PlantErrors::ftGain(const std::string& sensor) const {
  const ForceSensorError* own = entryOf(forceSensors, &ForceSensorError::sensor, sensor);
  return own ? own->gain : Vec6::Ones();
}

Vec3 PlantErrors::imuTilt(const std::string& imu) const {
  const ImuError* own = entryOf(imus, &ImuError::imu, imu);
  return own ? own->tilt : Vec3::Zero();
}

/// The drawn values the scenario reader would refuse (a resolved scenario.yaml must load again).
static void checkDrawn(const PlantErrors& e, const std::string& where) {
  for (const JointError& j : e.joints)
    if (std::abs(j.zeroOffset) > kMaxZeroOffset)
      throw ConfigError(where + ": plant_errors.budget.joint_offset_rad: joint '" + j.joint + "' draws a zero offset of " +
                        std::to_string(j.zeroOffset) + " rad (at most +-" + std::to_string(kMaxZeroOffset) + ")");
  for (const ImuError& u : e.imus)
    if (u.tilt.norm() > kMaxImuTilt)
      throw ConfigError(where + ": plant_errors.budget.imu_tilt_rad: IMU '" + u.imu + "' draws a tilt of " +
                        std::to_string(u.tilt.norm()) + " rad (at most " + std::to_string(kMaxImuTilt) + ")");
}

PlantErrors drawPlantErrors(const Model& model, const PlantErrors& e, std::uint64_t scenarioSeed, const std::string& where) {
  if (e.budget.empty()) return e;
  PlantErrors out = e;
  out.seed = e.seedOr(scenarioSeed);
  Draw draw(out.seed);
  // One fixed order of draws: links, joints, sensors, IMUs, table.
  drawLinks(model, e.budget, draw, out);
  drawJoints(model, e.budget, draw, out);
  drawSensors(model, e.budget, draw, out);
  for (int i = 0; i < 3; ++i) out.tableOffset[i] += draw(e.budget.tableOffset[i]);
  out.budget = ErrorBudget{};
  checkDrawn(out, where);
  return out;
}

std::vector<std::string> unknownPlantErrorNames(const Model& model, const PlantErrors& e) {
  std::vector<std::string> bad;
  for (const LinkError& l : e.links) {
    const Index f = model.find(Model::NameKind::Frame, l.link);
    if (f == kInvalidIndex || model.frames[f].type != FrameType::Link)
      bad.push_back("plant_errors.links." + l.link + ": the robot has no link '" + l.link + "'");
  }
  for (std::size_t i = 0; i < e.payloads.size(); ++i) {
    const Index f = model.find(Model::NameKind::Frame, e.payloads[i].link);
    if (f == kInvalidIndex || model.frames[f].type != FrameType::Link)
      bad.push_back("plant_errors.payloads[" + std::to_string(i) + "].link: the robot has no link '" +
                    e.payloads[i].link + "'");
  }
  for (const JointError& j : e.joints) {
    const Index b = model.find(Model::NameKind::Joint, j.joint);
    if (b == kInvalidIndex || !model.isActuated(b))
      bad.push_back("plant_errors.joints." + j.joint + ": the robot has no actuated joint '" + j.joint + "'");
  }
  for (const ForceSensorError& s : e.forceSensors)
    if (!model.has(Model::NameKind::ForceSensor, s.sensor))
      bad.push_back("plant_errors.force_sensors." + s.sensor + ": the robot has no force sensor '" + s.sensor + "'");
  for (const ImuError& u : e.imus)
    if (!model.has(Model::NameKind::Imu, u.imu))
      bad.push_back("plant_errors.imus." + u.imu + ": the robot has no IMU '" + u.imu + "'");
  return bad;
}

}  // namespace dmc::sim
