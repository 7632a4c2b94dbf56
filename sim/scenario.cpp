#include "scenario.hpp"
#include "scenario_sections.hpp"

#include "../src/config/yaml_reader.hpp"

#include <algorithm>
#include <cstdlib>
#include <iterator>
#include <ostream>
#include <filesystem>
#include <sstream>
#include <utility>
#include <vector>

namespace dmc::sim {
namespace {

using config::Yaml;

// Each section of the file has its reader and, next to it, its writer: the resolved scenario.yaml is
// written by the code that reads that section, field for field, so the two cannot drift apart (the
// round-trip test reads every scenario, writes it, reads that and writes it again). The writers assume
// the stream's precision is 17 significant digits (doubles round-trip).

const char* boolText(bool b) { return b ? "true" : "false"; }

void writeVec3(std::ostream& o, const Vec3& v) { o << "[" << v.x() << ", " << v.y() << ", " << v.z() << "]"; }

void writeNames(std::ostream& o, const std::vector<std::string>& names) {
  o << "[";
  for (std::size_t i = 0; i < names.size(); ++i) o << (i ? ", " : "") << names[i];
  o << "]";
}

std::vector<std::string> readNames(const Yaml& y) {
  std::vector<std::string> names;
  y.forEachListItem([&](const Yaml& i) { names.push_back(i.str()); });
  return names;
}

int positiveInt(const Yaml& y) {
  const double v = y.positive();
  if (v != std::floor(v) || v > 1e9) y.fail("must be a positive whole number");
  return static_cast<int>(v);
}

/// A path in the file, relative to the file's folder, that must name an existing file.
std::string existingFile(const Yaml& y, const std::string& scenarioPath) {
  const std::string f = (std::filesystem::path(scenarioPath).parent_path() / y.str()).lexically_normal().string();
  if (!std::filesystem::is_regular_file(f)) y.fail(f + ": file does not exist");
  return f;
}

// --- a contact material (scene.robot_material, scene.environment_material, bodies[].material)

void readMaterial(const Yaml& y, ContactMaterialParams& m) {
  y.allowOnly({"stiffness", "dissipation", "static_friction", "dynamic_friction", "viscous_friction"});
  if (y.has("stiffness")) m.stiffness = y.child("stiffness").positive();
  if (y.has("dissipation")) m.dissipation = y.child("dissipation").num();
  if (y.has("static_friction")) m.staticFriction = y.child("static_friction").num();
  if (y.has("dynamic_friction")) m.dynamicFriction = y.child("dynamic_friction").num();
  if (y.has("viscous_friction")) m.viscousFriction = y.child("viscous_friction").num();
  if (m.dissipation < 0 || m.staticFriction < 0 || m.dynamicFriction < 0 || m.viscousFriction < 0)
    y.fail("dissipation and friction coefficients must be >= 0");
  if (m.dynamicFriction > m.staticFriction) y.fail("dynamic_friction must not exceed static_friction");
}

void writeMaterial(std::ostream& o, const ContactMaterialParams& m) {
  o << "{stiffness: " << m.stiffness << ", dissipation: " << m.dissipation << ", static_friction: " << m.staticFriction
    << ", dynamic_friction: " << m.dynamicFriction << ", viscous_friction: " << m.viscousFriction << "}";
}

// --- format, robot, duration, seed, initial_posture

void readHeader(const Yaml& top, Scenario& s) {
  if (top.child("format").num() != 1.0) top.child("format").fail("unsupported format (this dmc reads format 1)");
  s.robot = existingFile(top.child("robot"), s.path);
  if (top.has("duration")) s.duration = top.child("duration").positive();
  if (top.has("seed")) {
    const double v = top.child("seed").num();
    if (v < 0 || v != std::floor(v) || v > 9.007199254740992e15) top.child("seed").fail("must be a whole number >= 0");
    s.seed = static_cast<std::uint64_t>(v);
  }
  if (top.has("initial_posture")) {
    s.initialPosture = top.child("initial_posture").str();
  }
}

void writeHeader(std::ostream& o, const Scenario& s) {
  o << "# resolved from " << s.path << "\nformat: 1\nrobot: " << std::filesystem::absolute(s.robot).string()
    << "\nduration: " << s.duration << "\nseed: " << s.seed << "\ninitial_posture: " << s.initialPosture << "\n";
}

// --- plan: {keyframes: FILE} or {file: FILE}

void readPlan(const Yaml& p, Scenario& s) {
  p.allowOnly({"keyframes", "file"});
  if (p.has("keyframes") == p.has("file")) p.fail("give either keyframes (a motion file) or file (a plan file)");
  const bool keyframes = p.has("keyframes");
  const std::string f = existingFile(p.child(keyframes ? "keyframes" : "file"), s.path);
  (keyframes ? s.planKeyframes : s.planFile) = std::filesystem::absolute(f).string();
}

void writePlan(std::ostream& o, const Scenario& s) {
  if (!s.planKeyframes.empty()) o << "plan: {keyframes: " << s.planKeyframes << "}\n";
  if (!s.planFile.empty()) o << "plan: {file: " << s.planFile << "}\n";
}

// --- initial_joints: {JOINT: rad, ...} (names are checked against the robot when the run starts)

void readInitialJoints(const Yaml& y, Scenario& s) {
  y.forEachMapItem([&](const std::string& k, const Yaml& v) { s.initialJoints.emplace_back(k, v.num()); });
}

void writeInitialJoints(std::ostream& o, const Scenario& s) {
  o << "initial_joints: {";
  for (std::size_t i = 0; i < s.initialJoints.size(); ++i)
    o << (i ? ", " : "") << s.initialJoints[i].first << ": " << s.initialJoints[i].second;
  o << "}\n";
}

// --- scene: ground, table, materials, sensor planes

SensorPlane readSensorPlane(const Yaml& y) {
  y.allowOnly({"sensor", "radius", "outward"});
  SensorPlane p;
  p.sensor = y.child("sensor").str();
  if (y.has("radius")) p.radius = y.child("radius").positive();
  if (y.has("outward")) {
    p.outward = y.child("outward").vec3();
    if (!(p.outward.norm() > 1e-9)) y.child("outward").fail("must not be zero");
    p.outward.normalize();
  }
  return p;
}

void writeSensorPlane(std::ostream& o, const SensorPlane& p) {
  o << "{sensor: " << p.sensor << ", radius: " << p.radius << ", outward: ";
  writeVec3(o, p.outward);
  o << "}";
}

void readTable(const Yaml& t, TableParams& table) {
  t.allowOnly({"enabled", "top_center", "size", "mesh_edge_length", "mesh_triangulation", "layer_thickness"});
  if (t.has("enabled")) table.enabled = t.child("enabled").boolean();
  if (t.has("top_center")) table.topCenter = t.child("top_center").vec3();
  if (t.has("size")) {
    table.size = t.child("size").vec3();
    if (!(table.size.minCoeff() > 0)) t.child("size").fail("every side must be > 0");
  }
  if (t.has("mesh_edge_length")) table.meshEdgeLength = t.child("mesh_edge_length").positive();
  if (t.has("mesh_triangulation")) {
    const std::string m = t.child("mesh_triangulation").str();
    if (m == "diagonal") table.meshTriangulation = MeshTriangulation::Diagonal;
    else if (m == "centroid") table.meshTriangulation = MeshTriangulation::Centroid;
    else t.child("mesh_triangulation").fail("must be diagonal or centroid");
  }
  if (t.has("layer_thickness")) table.layerThickness = t.child("layer_thickness").positive();
}

void writeTable(std::ostream& o, const TableParams& t) {
  o << "{enabled: " << boolText(t.enabled) << ", top_center: ";
  writeVec3(o, t.topCenter);
  o << ", size: ";
  writeVec3(o, t.size);
  o << ", mesh_edge_length: " << t.meshEdgeLength
    << ", mesh_triangulation: " << (t.meshTriangulation == MeshTriangulation::Diagonal ? "diagonal" : "centroid")
    << ", layer_thickness: " << t.layerThickness << "}";
}

void readScene(const Yaml& sc, SceneParams& scene) {
  sc.allowOnly({"ground", "ground_height", "table", "robot_material", "environment_material", "transition_velocity",
                "sensor_planes"});
  if (sc.has("sensor_planes"))
    sc.child("sensor_planes").forEachListItem([&](const Yaml& y) { scene.sensorPlanes.push_back(readSensorPlane(y)); });
  if (sc.has("ground")) scene.ground = sc.child("ground").boolean();
  if (sc.has("ground_height")) scene.groundHeight = sc.child("ground_height").num();
  if (sc.has("transition_velocity")) scene.transitionVelocity = sc.child("transition_velocity").positive();
  if (sc.has("table")) readTable(sc.child("table"), scene.table);
  if (sc.has("robot_material")) readMaterial(sc.child("robot_material"), scene.robotMaterial);
  if (sc.has("environment_material")) readMaterial(sc.child("environment_material"), scene.environmentMaterial);
}

void writeScene(std::ostream& o, const SceneParams& scene) {
  o << "scene:\n  ground: " << boolText(scene.ground) << "\n  ground_height: " << scene.groundHeight
    << "\n  transition_velocity: " << scene.transitionVelocity << "\n  table: ";
  writeTable(o, scene.table);
  o << "\n  robot_material: ";
  writeMaterial(o, scene.robotMaterial);
  o << "\n  environment_material: ";
  writeMaterial(o, scene.environmentMaterial);
  o << "\n  sensor_planes: [";
  for (std::size_t i = 0; i < scene.sensorPlanes.size(); ++i) {
    o << (i ? ", " : "");
    writeSensorPlane(o, scene.sensorPlanes[i]);
  }
  o << "]\n";
}

// --- plant: the plant's numerics {contact: analytic | mesh, armature_solve: step | stage,
//     integrator: rk3 | semi_implicit_euler | implicit_euler | ros2, reuse_sensed_dynamics: bool,
//     inverse_dynamics: bool, sensor_plates: bool, merge_fixed_links: bool}

/// Integrator's names in its enumerators' order.
constexpr const char* kIntegratorNames[] = {"rk3", "semi_implicit_euler", "implicit_euler", "ros2"};

void readPlantNumerics(const Yaml& y, SceneParams& scene) {
  y.allowOnly({"contact", "armature_solve", "integrator", "reuse_sensed_dynamics", "inverse_dynamics", "sensor_plates",
               "merge_fixed_links"});
  if (y.has("reuse_sensed_dynamics")) scene.reuseSensedDynamics = y.child("reuse_sensed_dynamics").boolean();
  if (y.has("inverse_dynamics")) scene.inverseDynamicsStart = y.child("inverse_dynamics").boolean();
  if (y.has("sensor_plates")) scene.sensorPlates = y.child("sensor_plates").boolean();
  if (y.has("merge_fixed_links")) scene.mergeFixedLinks = y.child("merge_fixed_links").boolean();
  if (y.has("integrator")) {
    const std::string m = y.child("integrator").str();
    const auto it = std::find(std::begin(kIntegratorNames), std::end(kIntegratorNames), m);
    if (it == std::end(kIntegratorNames)) y.child("integrator").fail("must be rk3, semi_implicit_euler, implicit_euler or ros2");
    scene.integrator = static_cast<Integrator>(it - std::begin(kIntegratorNames));
  }
  if (y.has("contact")) {
    const std::string m = y.child("contact").str();
    if (m == "analytic") scene.contactModel = ContactModel::Analytic;
    else if (m == "mesh") scene.contactModel = ContactModel::SimbodyMesh;
    else y.child("contact").fail("must be analytic or mesh");
  }
  if (y.has("armature_solve")) {
    const std::string m = y.child("armature_solve").str();
    if (m == "step") scene.armatureSolve = ArmatureSolve::PerStep;
    else if (m == "stage") scene.armatureSolve = ArmatureSolve::PerStage;
    else y.child("armature_solve").fail("must be step or stage");
  }
  if (contactImplicit(scene.integrator) && scene.contactModel != ContactModel::Analytic)
    y.fail("integrator " + std::string(kIntegratorNames[static_cast<int>(scene.integrator)]) +
           " needs contact: analytic (the mesh contact gives no damping to be implicit in)");
}

void writePlantNumerics(std::ostream& o, const SceneParams& scene) {
  o << "plant: {contact: " << (scene.contactModel == ContactModel::Analytic ? "analytic" : "mesh")
    << ", armature_solve: " << (scene.armatureSolve == ArmatureSolve::PerStep ? "step" : "stage")
    << ", integrator: " << kIntegratorNames[static_cast<int>(scene.integrator)]
    << ", reuse_sensed_dynamics: " << (scene.reuseSensedDynamics ? "true" : "false")
    << ", inverse_dynamics: " << (scene.inverseDynamicsStart ? "true" : "false")
    << ", sensor_plates: " << (scene.sensorPlates ? "true" : "false")
    << ", merge_fixed_links: " << (scene.mergeFixedLinks ? "true" : "false") << "}\n";
}

// --- metrics: {start_s}

void readMetrics(const Yaml& y, Scenario& s) {
  y.allowOnly({"start_s"});
  if (y.has("start_s")) {
    s.metricsStart = y.child("start_s").num();
    if (!(s.metricsStart >= 0)) y.child("start_s").fail("must be >= 0");
  }
}

void writeMetrics(std::ostream& o, const Scenario& s) { o << "metrics: {start_s: " << s.metricsStart << "}\n"; }

// --- disturbances: a list of pushes

Disturbance readDisturbance(const Yaml& y) {
  y.allowOnly({"link", "point", "force", "start", "duration"});
  Disturbance d;
  d.link = y.child("link").str();
  if (y.has("point")) d.point = y.child("point").vec3();
  d.force = y.child("force").vec3();
  d.start = y.child("start").num();
  d.duration = y.child("duration").positive();
  if (d.start < 0) y.child("start").fail("must be >= 0");
  return d;
}

void writeDisturbances(std::ostream& o, const std::vector<Disturbance>& ds) {
  o << "disturbances:" << (ds.empty() ? " []" : "");
  for (const auto& d : ds) {
    o << "\n  - {link: " << d.link << ", point: ";
    writeVec3(o, d.point);
    o << ", force: ";
    writeVec3(o, d.force);
    o << ", start: " << d.start << ", duration: " << d.duration << "}";
  }
  o << "\n";
}

// --- bodies: a list of pendulums, each with a pivot or aimed at a force sensor

/// `environment`: the material of a body whose own material is partly given.
void readBody(const Yaml& y, const ContactMaterialParams& environment, Scenario& s) {
  y.allowOnly({"name", "type", "mass", "radius", "pivot", "aim", "length", "axis", "release_angle", "release_time",
               "material"});
  const std::string type = y.child("type").str();
  if (type != "pendulum") y.child("type").fail("unknown body type '" + type + "' (known: pendulum)");
  PendulumParams p;
  p.name = y.child("name").str();
  p.mass = y.child("mass").positive();
  p.radius = y.child("radius").positive();
  if (y.has("aim") == y.has("pivot")) y.fail("give exactly one of pivot (world, m) or aim (a force sensor)");
  if (y.has("aim") && y.has("axis")) y.child("axis").fail("an aimed pendulum's axis follows from the sensor plane");
  s.pendulumAim.push_back(y.has("aim") ? y.child("aim").str() : std::string());
  if (y.has("pivot")) p.pivot = y.child("pivot").vec3();
  if (y.has("material")) {
    p.material = environment;
    readMaterial(y.child("material"), *p.material);
  }
  p.length = y.child("length").positive();
  if (p.length <= p.radius) y.child("length").fail("must exceed the radius");
  if (y.has("axis")) {
    p.axis = y.child("axis").vec3();
    if (!(p.axis.norm() > 1e-9)) y.child("axis").fail("must not be zero");
  }
  if (y.has("release_angle")) p.releaseAngle = y.child("release_angle").num();
  if (y.has("release_time")) p.releaseTime = y.child("release_time").num();
  s.scene.pendulums.push_back(p);
}

void writeBody(std::ostream& o, const PendulumParams& p, const std::string& aim) {
  o << "\n  - {name: " << p.name << ", type: pendulum, mass: " << p.mass << ", radius: " << p.radius;
  if (!aim.empty()) {
    o << ", aim: " << aim;
  } else {
    o << ", pivot: ";
    writeVec3(o, p.pivot);
    o << ", axis: ";
    writeVec3(o, p.axis);
  }
  o << ", length: " << p.length;
  if (p.material) {
    o << ", material: ";
    writeMaterial(o, *p.material);
  }
  o << ", release_angle: " << p.releaseAngle << ", release_time: " << p.releaseTime << "}";
}

void writeBodies(std::ostream& o, const Scenario& s) {
  o << "bodies:" << (s.scene.pendulums.empty() ? " []" : "");
  for (std::size_t k = 0; k < s.scene.pendulums.size(); ++k)
    writeBody(o, s.scene.pendulums[k], k < s.pendulumAim.size() ? s.pendulumAim[k] : std::string());
  o << "\n";
}

// --- timing: the firmware rate and the co-simulation's steps

void readTiming(const Yaml& t, CosimParams& c) {
  t.allowOnly({"tick_rate", "ticks_per_mechanical_step", "ticks_per_frame", "command_latency_ticks"});
  if (t.has("tick_rate")) c.tickRate = t.child("tick_rate").positive();
  if (t.has("ticks_per_mechanical_step")) c.ticksPerMechanicalStep = positiveInt(t.child("ticks_per_mechanical_step"));
  if (t.has("ticks_per_frame")) c.ticksPerFrame = positiveInt(t.child("ticks_per_frame"));
  if (t.has("command_latency_ticks")) {
    const double v = t.child("command_latency_ticks").num();
    if (v < 0 || v != std::floor(v) || v > 1e9) t.child("command_latency_ticks").fail("must be a whole number in [0, 1e9]");
    c.commandLatencyTicks = static_cast<int>(v);
  }
}

void writeTiming(std::ostream& o, const CosimParams& c) {
  o << "timing: {tick_rate: " << c.tickRate << ", ticks_per_mechanical_step: " << c.ticksPerMechanicalStep
    << ", ticks_per_frame: " << c.ticksPerFrame << ", command_latency_ticks: " << c.commandLatencyTicks << "}\n";
}

// --- actuators: gear friction, ADC noise, the firmware's friction compensation

void readActuators(const Yaml& a, CosimParams& c) {
  a.allowOnly({"coulomb_friction", "viscous_friction", "adc_noise_counts", "friction_comp_fraction",
               "friction_comp_band_radps"});
  if (a.has("friction_comp_fraction")) {
    c.frictionCompFraction = a.child("friction_comp_fraction").num();
    if (!(c.frictionCompFraction >= 0 && c.frictionCompFraction <= 1.0))
      a.child("friction_comp_fraction").fail("must be in [0, 1] (more than the friction drives the joint)");
  }
  if (a.has("friction_comp_band_radps")) {
    c.frictionCompBand = a.child("friction_comp_band_radps").positive();
    // Narrower than the gear model's stiction transition, the compensation would out-push the friction
    // near rest (negative damping).
    if (c.frictionCompBand < ActuatorParams{}.frictionSmoothing)
      a.child("friction_comp_band_radps").fail("must be at least the gear model's stiction transition (" +
                                               std::to_string(ActuatorParams{}.frictionSmoothing) + " rad/s)");
  }
  if (a.has("coulomb_friction")) c.coulombFriction = a.child("coulomb_friction").num();
  if (a.has("viscous_friction")) c.viscousFriction = a.child("viscous_friction").num();
  if (a.has("adc_noise_counts")) c.adcNoiseCounts = a.child("adc_noise_counts").num();
  if (c.coulombFriction < 0 || c.viscousFriction < 0 || c.adcNoiseCounts < 0) a.fail("friction and noise must be >= 0");
}

void writeActuators(std::ostream& o, const CosimParams& c) {
  o << "actuators: {coulomb_friction: " << c.coulombFriction << ", viscous_friction: " << c.viscousFriction
    << ", adc_noise_counts: " << c.adcNoiseCounts << ", friction_comp_fraction: " << c.frictionCompFraction
    << ", friction_comp_band_radps: " << c.frictionCompBand << "}\n";
}

// --- sensors: noise and bias of the F/T sensors and IMUs, one table for both directions

using NoiseKey = std::pair<const char*, double SensorNoise::*>;
constexpr NoiseKey kNoiseKeys[] = {
    {"force_noise_N", &SensorNoise::forceN},          {"moment_noise_Nm", &SensorNoise::momentNm},
    {"force_bias_N", &SensorNoise::forceBiasN},       {"moment_bias_Nm", &SensorNoise::momentBiasNm},
    {"accel_noise_mps2", &SensorNoise::accelMps2},    {"accel_bias_mps2", &SensorNoise::accelBiasMps2},
    {"gyro_noise_radps", &SensorNoise::gyroRadps},    {"gyro_bias_radps", &SensorNoise::gyroBiasRadps}};

void readSensors(const Yaml& y, SensorNoise& n) {
  std::vector<std::string> names;
  for (const auto& k : kNoiseKeys) names.emplace_back(k.first);
  y.allowOnlyRange(names);
  for (const auto& [key, field] : kNoiseKeys)
    if (y.has(key)) {
      n.*field = y.child(key).num();
      if (!(n.*field >= 0)) y.child(key).fail("must be >= 0 (a standard deviation)");
    }
}

void writeSensors(std::ostream& o, const SensorNoise& n) {
  o << "sensors: {";
  for (std::size_t i = 0; i < std::size(kNoiseKeys); ++i)
    o << (i ? ", " : "") << kNoiseKeys[i].first << ": " << n.*kNoiseKeys[i].second;
  o << "}\n";
}

// --- controller

struct ModeName {
  const char* name;
  int mode;
  bool compliance;
};
// "compliance" is POSITION with the damping-control baseline; the writer finds it by the flag.
constexpr ModeName kModes[] = {{"position", DMC_FW_MODE_POSITION, false},
                               {"damp", DMC_FW_MODE_DAMP, false},
                               {"off", DMC_FW_MODE_OFF, false},
                               {"torque", DMC_FW_MODE_CURRENT_TORQUE, false},
                               {"compliance", DMC_FW_MODE_POSITION, true}};

void readMode(const Yaml& y, ControllerSettings& c) {
  const std::string m = y.str();
  for (const ModeName& k : kModes)
    if (m == k.name) {
      c.mode = k.mode;
      if (k.compliance) c.compliance = true;
      return;
    }
  y.fail("unknown mode '" + m + "' (known: position, compliance, torque, damp, off)");
}

const char* modeName(const ControllerSettings& c) {
  if (c.compliance) return "compliance";
  for (const ModeName& k : kModes)
    if (!k.compliance && k.mode == c.mode) return k.name;
  return "off";
}

/// A dmc config read from `y` must pass its own check(); its message then names `y`'s file and key too.
template <class Config>
void checkAt(const Yaml& y, const Config& c) {
  try {
    c.check();
  } catch (const ConfigError& err) {
    y.fail(err.what());
  }
}

/// controller.estimator: the weights of dmc::ContactWrenchEstimatorConfig (its check() names the rule broken).
void readEstimator(const Yaml& e, ControllerSettings& s) {
  e.allowOnly({"root_force_weight", "root_moment_weight", "joint_weight", "force_regularization", "moment_regularization",
               "coriolis", "plan_prior", "gyro_derivative_stages", "gyro_derivative_cutoff_hz"});
  ContactWrenchEstimatorConfig& c = s.estimator;
  const std::pair<const char*, double*> numbers[] = {
      {"root_force_weight", &c.rootForceWeight}, {"root_moment_weight", &c.rootMomentWeight}, {"joint_weight", &c.jointWeight},
      {"force_regularization", &c.forceRegularization}, {"moment_regularization", &c.momentRegularization}};
  for (const auto& [key, value] : numbers)
    if (e.has(key)) *value = e.child(key).num();
  if (e.has("coriolis")) c.coriolis = e.child("coriolis").boolean();
  if (e.has("plan_prior")) s.estimatorPlanPrior = e.child("plan_prior").boolean();
  if (e.has("gyro_derivative_stages")) {
    s.gyroDerivativeStages = positiveInt(e.child("gyro_derivative_stages"));
    if (s.gyroDerivativeStages > 2) e.child("gyro_derivative_stages").fail("must be 1 or 2");
  }
  if (e.has("gyro_derivative_cutoff_hz")) {
    s.gyroDerivativeCutoffHz = e.child("gyro_derivative_cutoff_hz").num();
    if (!(s.gyroDerivativeCutoffHz > 0.0)) e.child("gyro_derivative_cutoff_hz").fail("must be > 0 Hz");
  }
  checkAt(e, c);
}

void writeEstimator(std::ostream& o, const ControllerSettings& s) {
  const ContactWrenchEstimatorConfig& c = s.estimator;
  o << "{root_force_weight: " << c.rootForceWeight << ", root_moment_weight: " << c.rootMomentWeight
    << ", joint_weight: " << c.jointWeight << ", force_regularization: " << c.forceRegularization
    << ", moment_regularization: " << c.momentRegularization << ", coriolis: " << boolText(c.coriolis)
    << ", plan_prior: " << boolText(s.estimatorPlanPrior) << ", gyro_derivative_stages: " << s.gyroDerivativeStages
    << ", gyro_derivative_cutoff_hz: " << s.gyroDerivativeCutoffHz << "}";
}

/// controller.contact_detection: dmc::ContactDetectionConfig (its check() names the rule broken).
void readDetection(const Yaml& y, ControllerSettings& s) {
  y.allowOnly({"enabled", "on_force_N", "off_force_N", "on_samples", "off_samples", "max_gap_m"});
  ContactDetectionConfig& d = s.detection;
  if (y.has("enabled")) d.enabled = y.child("enabled").boolean();
  if (y.has("on_force_N")) d.onForce = y.child("on_force_N").num();
  if (y.has("off_force_N")) d.offForce = y.child("off_force_N").num();
  if (y.has("on_samples")) d.onSamples = positiveInt(y.child("on_samples"));
  if (y.has("off_samples")) d.offSamples = positiveInt(y.child("off_samples"));
  if (y.has("max_gap_m")) d.maxGap = y.child("max_gap_m").num();
  checkAt(y, d);
}

void writeDetection(std::ostream& o, const ContactDetectionConfig& d) {
  o << "{enabled: " << boolText(d.enabled) << ", on_force_N: " << d.onForce << ", off_force_N: " << d.offForce
    << ", on_samples: " << d.onSamples << ", off_samples: " << d.offSamples << ", max_gap_m: " << d.maxGap << "}";
}

/// controller.com_offset: dmc::ComOffsetConfig, the model-error estimate (its check() names the rule broken).
void readComOffset(const Yaml& y, ControllerSettings& s) {
  y.allowOnly({"rate_per_s", "max_m"});
  if (y.has("rate_per_s")) s.comOffset.rate = y.child("rate_per_s").num();
  if (y.has("max_m")) s.comOffset.max = y.child("max_m").num();
  checkAt(y, s.comOffset);
}

void writeComOffset(std::ostream& o, const ComOffsetConfig& c) {
  o << "{rate_per_s: " << c.rate << ", max_m: " << c.max << "}";
}

void readController(const Yaml& c, ControllerSettings& s) {
  c.allowOnly({"mode", "bandwidth_hz", "damping_ratio", "kp_max", "kd_max", "contacts", "stabilizer", "friction",
               "fz_min", "zmp_height_contacts", "free_contacts", "friction_compensation", "contact_timing_offset_s",
               "cycle_feedback_gain", "cycle_feedback_odometry", "estimator", "contact_detection", "com_offset"});
  if (c.has("estimator")) readEstimator(c.child("estimator"), s);
  if (c.has("com_offset")) readComOffset(c.child("com_offset"), s);
  if (c.has("contact_detection")) readDetection(c.child("contact_detection"), s);
  if (c.has("cycle_feedback_gain")) {
    s.cycleFeedbackGain = c.child("cycle_feedback_gain").num();
    if (!(s.cycleFeedbackGain >= 0.0 && s.cycleFeedbackGain <= 2.0)) c.child("cycle_feedback_gain").fail("must be in [0, 2]");
  }
  if (c.has("cycle_feedback_odometry")) s.cycleFeedbackOdometry = c.child("cycle_feedback_odometry").boolean();
  if (c.has("free_contacts")) s.freeContacts = readNames(c.child("free_contacts"));
  if (c.has("friction_compensation")) s.frictionCompensation = c.child("friction_compensation").boolean();
  if (c.has("contact_timing_offset_s")) {
    s.contactTimingOffset = c.child("contact_timing_offset_s").num();
    if (std::abs(s.contactTimingOffset) > 1.0) c.child("contact_timing_offset_s").fail("must be within +-1 s");
  }
  if (c.has("friction")) s.friction = c.child("friction").positive();
  if (c.has("fz_min")) {
    s.fzMin = c.child("fz_min").num();
    if (!(s.fzMin >= 0)) c.child("fz_min").fail("must be >= 0");
  }
  if (c.has("zmp_height_contacts")) s.zmpHeightContacts = readNames(c.child("zmp_height_contacts"));
  if (c.has("mode")) readMode(c.child("mode"), s);
  if (c.has("contacts")) s.contacts = readNames(c.child("contacts"));
  if (c.has("stabilizer")) s.stabilizer = c.child("stabilizer").boolean();
  if (c.has("bandwidth_hz")) s.bandwidthHz = c.child("bandwidth_hz").positive();
  if (c.has("damping_ratio")) s.dampingRatio = c.child("damping_ratio").num();
  if (c.has("kp_max")) s.kpMax = c.child("kp_max").num();
  if (c.has("kd_max")) s.kdMax = c.child("kd_max").num();
  if (s.dampingRatio < 0 || s.kpMax < 0 || s.kdMax < 0) c.fail("damping_ratio and gain limits must be >= 0");
}

void writeController(std::ostream& o, const ControllerSettings& c) {
  o << "controller: {mode: " << modeName(c) << ", bandwidth_hz: " << c.bandwidthHz << ", damping_ratio: " << c.dampingRatio
    << ", kp_max: " << c.kpMax << ", kd_max: " << c.kdMax << ", contacts: ";
  writeNames(o, c.contacts);
  o << ", stabilizer: " << boolText(c.stabilizer) << ", friction: " << c.friction << ", fz_min: " << c.fzMin
    << ", zmp_height_contacts: ";
  writeNames(o, c.zmpHeightContacts);
  o << ", free_contacts: ";
  writeNames(o, c.freeContacts);
  o << ", friction_compensation: " << boolText(c.frictionCompensation)
    << ", contact_timing_offset_s: " << c.contactTimingOffset << ", cycle_feedback_gain: " << c.cycleFeedbackGain
    << ", cycle_feedback_odometry: " << boolText(c.cycleFeedbackOdometry) << ", estimator: ";
  writeEstimator(o, c);
  o << ", contact_detection: ";
  writeDetection(o, c.detection);
  o << ", com_offset: ";
  writeComOffset(o, c.comOffset);
  o << "}\n";
}

}  // namespace

Scenario loadScenario(const std::string& path, const std::vector<std::string>& overrides) {
  YAML::Node root = config::parseConfigFile(path);
  config::applyEdits(root, overrides);
  const Yaml top = Yaml::config(root, overrides.empty() ? path : path + " (with --set edits)");
  top.allowOnly({"format", "robot", "duration", "seed", "initial_posture", "initial_joints", "scene", "timing",
                 "actuators", "sensors", "controller", "disturbances", "bodies", "metrics", "plan", "plant", "plant_errors"});
  Scenario s;
  s.path = path;
  readHeader(top, s);
  if (top.has("plan")) readPlan(top.child("plan"), s);
  if (top.has("initial_joints")) readInitialJoints(top.child("initial_joints"), s);
  if (top.has("scene")) readScene(top.child("scene"), s.scene);
  if (top.has("timing")) readTiming(top.child("timing"), s.cosim);
  if (top.has("plant")) readPlantNumerics(top.child("plant"), s.scene);
  if (top.has("actuators")) readActuators(top.child("actuators"), s.cosim);
  if (top.has("metrics")) readMetrics(top.child("metrics"), s);
  if (top.has("disturbances"))
    top.child("disturbances").forEachListItem([&](const Yaml& y) { s.scene.disturbances.push_back(readDisturbance(y)); });
  if (top.has("bodies"))  // after the scene: a body's material starts from the environment's
    top.child("bodies").forEachListItem([&](const Yaml& y) { readBody(y, s.scene.environmentMaterial, s); });
  if (top.has("sensors")) readSensors(top.child("sensors"), s.cosim.sensors);
  if (top.has("controller")) readController(top.child("controller"), s.controller);
  if (top.has("plant_errors")) readPlantErrors(top.child("plant_errors"), s.cosim.errors);
  s.cosim.seed = s.seed;
  return s;
}

std::string resolvedScenarioYaml(const Scenario& s) {
  std::ostringstream o;
  o.precision(17);
  writeHeader(o, s);
  writeInitialJoints(o, s);
  writeScene(o, s.scene);
  writeMetrics(o, s);
  writeDisturbances(o, s.scene.disturbances);
  writeBodies(o, s);
  writeTiming(o, s.cosim);
  writePlantNumerics(o, s.scene);
  writeActuators(o, s.cosim);
  writeSensors(o, s.cosim.sensors);
  writeController(o, s.controller);
  writePlantErrors(o, s.cosim.errors);
  writePlan(o, s);
  return o.str();
}

}  // namespace dmc::sim
