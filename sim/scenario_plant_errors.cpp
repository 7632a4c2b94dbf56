// The scenario's plant_errors: section (sim/plant_errors.hpp for what each value does).
#include "scenario_sections.hpp"

#include "../src/config/yaml_reader.hpp"

#include <cmath>

namespace dmc::sim {
namespace {

using config::Yaml;

double scale(const Yaml& y) {
  const double v = y.num();
  if (!(v > 0.0)) y.fail("must be > 0 (a scale)");
  return v;
}

double nonNegative(const Yaml& y, const char* what) {
  const double v = y.num();
  if (!(v >= 0.0)) y.fail(std::string("must be >= 0 (") + what + ")");
  return v;
}

double probability(const Yaml& y) {
  const double v = y.num();
  if (!(v >= 0.0 && v <= 1.0)) y.fail("must be a probability in [0, 1]");
  return v;
}

void writeVec(std::ostream& o, const double* v, int n) {
  o << "[";
  for (int i = 0; i < n; ++i) o << (i ? ", " : "") << v[i];
  o << "]";
}

// --- links, payloads

void readLinks(const Yaml& y, PlantErrors& e) {
  y.forEachMapItem([&](const std::string& name, const Yaml& l) {
    l.allowOnly({"mass_scale", "com_offset_m", "inertia_scale"});
    LinkError le{name};
    if (l.has("mass_scale")) le.massScale = scale(l.child("mass_scale"));
    if (l.has("com_offset_m")) le.comOffset = l.child("com_offset_m").vec3();
    if (l.has("inertia_scale")) le.inertiaScale = scale(l.child("inertia_scale"));
    e.links.push_back(le);
  });
}

void readPayloads(const Yaml& y, PlantErrors& e) {
  y.forEachListItem([&](const Yaml& p) {
    p.allowOnly({"link", "mass_kg", "point_m"});
    Payload pl;
    pl.link = p.child("link").str();
    pl.mass = p.child("mass_kg").positive();
    if (p.has("point_m")) pl.point = p.child("point_m").vec3();
    e.payloads.push_back(pl);
  });
}

// --- joints, force sensors, IMUs

void readJoints(const Yaml& y, PlantErrors& e) {
  y.forEachMapItem([&](const std::string& name, const Yaml& j) {
    j.allowOnly({"zero_offset_rad", "friction_scale", "stiffness_Nm_per_rad", "damping_Nms_per_rad"});
    JointError je{name};
    if (j.has("zero_offset_rad")) je.zeroOffset = j.child("zero_offset_rad").num();
    if (std::abs(je.zeroOffset) > kMaxZeroOffset) j.child("zero_offset_rad").fail("must be within +-0.5 rad (a calibration error)");
    if (j.has("friction_scale")) je.frictionScale = nonNegative(j.child("friction_scale"), "a friction scale");
    if (j.has("stiffness_Nm_per_rad")) je.stiffness = nonNegative(j.child("stiffness_Nm_per_rad"), "a stiffness");
    if (j.has("damping_Nms_per_rad")) je.damping = nonNegative(j.child("damping_Nms_per_rad"), "a damping");
    e.joints.push_back(je);
  });
}

void readForceSensors(const Yaml& y, PlantErrors& e) {
  y.forEachMapItem([&](const std::string& name, const Yaml& s) {
    s.allowOnly({"gain"});
    ForceSensorError fe{name};
    const Yaml g = s.child("gain");
    if (g.node().IsScalar()) {
      fe.gain.setConstant(scale(g));
    } else {
      if (!g.node().IsSequence() || g.node().size() != 6) g.fail("must be a number or a list of 6 (fx fy fz nx ny nz)");
      int i = 0;
      g.forEachListItem([&](const Yaml& v) { fe.gain[i++] = scale(v); });
    }
    e.forceSensors.push_back(fe);
  });
}

void readImus(const Yaml& y, PlantErrors& e) {
  y.forEachMapItem([&](const std::string& name, const Yaml& u) {
    u.allowOnly({"tilt_rad"});
    ImuError ie{name};
    ie.tilt = u.child("tilt_rad").vec3();
    if (ie.tilt.norm() > kMaxImuTilt) u.child("tilt_rad").fail("must be under 0.2 rad (a mounting error)");
    e.imus.push_back(ie);
  });
}

// --- drifts, bus, budget

void readDrift(const Yaml& y, PlantErrors& e) {
  y.allowOnly({"ft_force_N_per_sqrt_s", "ft_moment_Nm_per_sqrt_s", "accel_bias_mps2_per_sqrt_s", "gyro_bias_radps_per_sqrt_s"});
  const char* what = "a random walk's intensity";
  if (y.has("ft_force_N_per_sqrt_s")) e.ftForceWalk = nonNegative(y.child("ft_force_N_per_sqrt_s"), what);
  if (y.has("ft_moment_Nm_per_sqrt_s")) e.ftMomentWalk = nonNegative(y.child("ft_moment_Nm_per_sqrt_s"), what);
  if (y.has("accel_bias_mps2_per_sqrt_s")) e.accelBiasWalk = nonNegative(y.child("accel_bias_mps2_per_sqrt_s"), what);
  if (y.has("gyro_bias_radps_per_sqrt_s")) e.gyroBiasWalk = nonNegative(y.child("gyro_bias_radps_per_sqrt_s"), what);
}

void readBus(const Yaml& y, PlantErrors& e) {
  y.allowOnly({"command_loss", "state_loss", "latency_jitter_ticks"});
  if (y.has("command_loss")) e.commandLoss = probability(y.child("command_loss"));
  if (y.has("state_loss")) e.stateLoss = probability(y.child("state_loss"));
  if (y.has("latency_jitter_ticks")) {
    const Yaml j = y.child("latency_jitter_ticks");
    const double v = j.num();
    if (v < 0 || v != std::floor(v) || v > 4000) j.fail("must be a whole number of ticks in [0, 4000]");
    e.latencyJitterTicks = static_cast<int>(v);
  }
}

void readBudget(const Yaml& y, ErrorBudget& b) {
  y.allowOnly({"mass_scale", "com_offset_m", "inertia_scale", "joint_offset_rad", "friction_scale", "ft_gain",
               "imu_tilt_rad", "table_offset_m"});
  const char* what = "a bound";
  const std::pair<const char*, double ErrorBudget::*> keys[] = {
      {"mass_scale", &ErrorBudget::massScale},         {"com_offset_m", &ErrorBudget::comOffset},
      {"inertia_scale", &ErrorBudget::inertiaScale},   {"joint_offset_rad", &ErrorBudget::jointOffset},
      {"friction_scale", &ErrorBudget::frictionScale}, {"ft_gain", &ErrorBudget::ftGain},
      {"imu_tilt_rad", &ErrorBudget::imuTilt}};
  for (const auto& [key, field] : keys)
    if (y.has(key)) b.*field = nonNegative(y.child(key), what);
  for (const char* key : {"mass_scale", "inertia_scale", "ft_gain", "friction_scale"})
    if (y.has(key) && y.child(key).num() >= 1.0) y.child(key).fail("must be < 1 (scales are drawn in 1 +- bound)");
  if (y.has("table_offset_m")) {
    b.tableOffset = y.child("table_offset_m").vec3();
    if (!(b.tableOffset.minCoeff() >= 0.0)) y.child("table_offset_m").fail("must be >= 0 (bounds)");
  }
}

void writeBudget(std::ostream& o, const ErrorBudget& b) {
  o << "  budget: {mass_scale: " << b.massScale << ", com_offset_m: " << b.comOffset << ", inertia_scale: "
    << b.inertiaScale << ", joint_offset_rad: " << b.jointOffset << ", friction_scale: " << b.frictionScale
    << ", ft_gain: " << b.ftGain << ", imu_tilt_rad: " << b.imuTilt << ", table_offset_m: ";
  writeVec(o, b.tableOffset.data(), 3);
  o << "}\n";
}

void writeEntries(std::ostream& o, const PlantErrors& e) {
  o << "  links: {";
  for (std::size_t i = 0; i < e.links.size(); ++i) {
    const LinkError& l = e.links[i];
    o << (i ? ", " : "") << l.link << ": {mass_scale: " << l.massScale << ", com_offset_m: ";
    writeVec(o, l.comOffset.data(), 3);
    o << ", inertia_scale: " << l.inertiaScale << "}";
  }
  o << "}\n  payloads: [";
  for (std::size_t i = 0; i < e.payloads.size(); ++i) {
    o << (i ? ", " : "") << "{link: " << e.payloads[i].link << ", mass_kg: " << e.payloads[i].mass << ", point_m: ";
    writeVec(o, e.payloads[i].point.data(), 3);
    o << "}";
  }
  o << "]\n  joints: {";
  for (std::size_t i = 0; i < e.joints.size(); ++i)
    o << (i ? ", " : "") << e.joints[i].joint << ": {zero_offset_rad: " << e.joints[i].zeroOffset
      << ", friction_scale: " << e.joints[i].frictionScale << ", stiffness_Nm_per_rad: " << e.joints[i].stiffness
      << ", damping_Nms_per_rad: " << e.joints[i].damping << "}";
  o << "}\n  force_sensors: {";
  for (std::size_t i = 0; i < e.forceSensors.size(); ++i) {
    o << (i ? ", " : "") << e.forceSensors[i].sensor << ": {gain: ";
    writeVec(o, e.forceSensors[i].gain.data(), 6);
    o << "}";
  }
  o << "}\n  imus: {";
  for (std::size_t i = 0; i < e.imus.size(); ++i) {
    o << (i ? ", " : "") << e.imus[i].imu << ": {tilt_rad: ";
    writeVec(o, e.imus[i].tilt.data(), 3);
    o << "}";
  }
  o << "}\n";
}

}  // namespace

void readPlantErrors(const Yaml& y, PlantErrors& e) {
  y.allowOnly({"seed", "mass_scale", "links", "payloads", "friction_scale", "joint_stiffness_Nm_per_rad",
               "joint_damping_Nms_per_rad", "joints", "force_sensors", "imus",
               "drift", "table_offset_m", "bus", "budget"});
  if (y.has("seed")) {
    const double v = y.child("seed").num();
    if (v < 0 || v != std::floor(v) || v > 9.007199254740992e15) y.child("seed").fail("must be a whole number >= 0");
    e.seed = static_cast<std::uint64_t>(v);
  }
  if (y.has("mass_scale")) e.massScale = scale(y.child("mass_scale"));
  if (y.has("links")) readLinks(y.child("links"), e);
  if (y.has("payloads")) readPayloads(y.child("payloads"), e);
  if (y.has("friction_scale")) e.frictionScale = nonNegative(y.child("friction_scale"), "a friction scale");
  if (y.has("joint_stiffness_Nm_per_rad"))
    e.jointStiffness = nonNegative(y.child("joint_stiffness_Nm_per_rad"), "a stiffness");
  if (y.has("joint_damping_Nms_per_rad")) e.jointDamping = nonNegative(y.child("joint_damping_Nms_per_rad"), "a damping");
  if (y.has("joints")) readJoints(y.child("joints"), e);
  if (y.has("force_sensors")) readForceSensors(y.child("force_sensors"), e);
  if (y.has("imus")) readImus(y.child("imus"), e);
  if (y.has("drift")) readDrift(y.child("drift"), e);
  if (y.has("table_offset_m")) e.tableOffset = y.child("table_offset_m").vec3();
  if (y.has("bus")) readBus(y.child("bus"), e);
  if (y.has("budget")) readBudget(y.child("budget"), e.budget);
}

void writePlantErrors(std::ostream& o, const PlantErrors& e) {
  if (e.nominal()) return;
  o << "plant_errors:\n  seed: " << e.seed << "\n  mass_scale: " << e.massScale << "\n  friction_scale: " << e.frictionScale
    << "\n  joint_stiffness_Nm_per_rad: " << e.jointStiffness << "\n  joint_damping_Nms_per_rad: " << e.jointDamping << "\n";
  writeEntries(o, e);
  o << "  drift: {ft_force_N_per_sqrt_s: " << e.ftForceWalk << ", ft_moment_Nm_per_sqrt_s: " << e.ftMomentWalk
    << ", accel_bias_mps2_per_sqrt_s: " << e.accelBiasWalk << ", gyro_bias_radps_per_sqrt_s: " << e.gyroBiasWalk
    << "}\n  table_offset_m: ";
  writeVec(o, e.tableOffset.data(), 3);
  o << "\n  bus: {command_loss: " << e.commandLoss << ", state_loss: " << e.stateLoss
    << ", latency_jitter_ticks: " << e.latencyJitterTicks << "}\n";
  writeBudget(o, e.budget);
}

}  // namespace dmc::sim
