#include "scenario.hpp"

#include "../src/config/yaml_reader.hpp"

#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <utility>
#include <vector>

namespace dmc::sim {
namespace {

using config::Yaml;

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

int positiveInt(const Yaml& y) {
  const double v = y.positive();
  if (v != std::floor(v) || v > 1e9) y.fail("must be a positive whole number");
  return static_cast<int>(v);
}

}  // namespace

Scenario loadScenario(const std::string& path, const std::vector<std::string>& overrides) {
  YAML::Node root = config::parseYamlFile(path, config::readTextFile(path));
  config::applyEdits(root, overrides);
  const Yaml top(root, overrides.empty() ? path : path + " (with --set edits)");
  top.allowOnly({"format", "robot", "duration", "seed", "initial_posture", "initial_joints", "scene", "timing",
                "actuators", "sensors", "controller", "disturbances", "bodies", "metrics", "plan"});
  if (top.child("format").num() != 1.0) top.child("format").fail("unsupported format (this dmc reads format 1)");
  Scenario s;
  s.path = path;
  const std::filesystem::path robot = top.child("robot").str();
  s.robot = (std::filesystem::path(path).parent_path() / robot).lexically_normal().string();
  if (!std::filesystem::is_regular_file(s.robot)) top.child("robot").fail(s.robot + ": file does not exist");
  if (top.has("duration")) s.duration = top.child("duration").positive();
  if (top.has("seed")) {
    const double v = top.child("seed").num();
    if (v < 0 || v != std::floor(v) || v > 9.007199254740992e15) top.child("seed").fail("must be a whole number >= 0");
    s.seed = static_cast<std::uint64_t>(v);
  }
  if (top.has("initial_posture")) {
    s.initialPosture = top.child("initial_posture").str();
    if (s.initialPosture != "sitting") top.child("initial_posture").fail("unknown posture (known: sitting)");
  }
  if (top.has("plan")) {
    const Yaml p = top.child("plan");
    p.allowOnly({"keyframes", "file"});
    if (p.has("keyframes") == p.has("file")) p.fail("give either keyframes (a motion file) or file (a plan file)");
    const char* key = p.has("keyframes") ? "keyframes" : "file";
    const std::string f =
        (std::filesystem::path(path).parent_path() / p.child(key).str()).lexically_normal().string();
    if (!std::filesystem::is_regular_file(f)) p.child(key).fail(f + ": file does not exist");
    (p.has("keyframes") ? s.planKeyframes : s.planFile) = std::filesystem::absolute(f).string();
  }
  if (top.has("initial_joints"))  // names are checked against the robot when the run starts
    top.child("initial_joints").forEachMapItem(
        [&](const std::string& k, const Yaml& y) { s.initialJoints.emplace_back(k, y.num()); });
  if (top.has("scene")) {
    const Yaml sc = top.child("scene");
    sc.allowOnly({"ground", "ground_height", "table", "robot_material", "environment_material", "transition_velocity",
                  "sensor_planes"});
    if (sc.has("sensor_planes"))
      sc.child("sensor_planes").forEachListItem([&](const Yaml& y) {
        y.allowOnly({"sensor", "radius", "outward"});
        SensorPlane p;
        p.sensor = y.child("sensor").str();
        if (y.has("radius")) p.radius = y.child("radius").positive();
        if (y.has("outward")) {
          p.outward = y.child("outward").vec3();
          if (!(p.outward.norm() > 1e-9)) y.child("outward").fail("must not be zero");
          p.outward.normalize();
        }
        s.scene.sensorPlanes.push_back(p);
      });
    if (sc.has("ground")) s.scene.ground = sc.child("ground").boolean();
    if (sc.has("ground_height")) s.scene.groundHeight = sc.child("ground_height").num();
    if (sc.has("transition_velocity")) s.scene.transitionVelocity = sc.child("transition_velocity").positive();
    if (sc.has("table")) {
      const Yaml t = sc.child("table");
      t.allowOnly({"enabled", "top_center", "size", "mesh_edge_length", "layer_thickness"});
      if (t.has("enabled")) s.scene.table.enabled = t.child("enabled").boolean();
      if (t.has("top_center")) s.scene.table.topCenter = t.child("top_center").vec3();
      if (t.has("size")) {
        s.scene.table.size = t.child("size").vec3();
        if (!(s.scene.table.size.minCoeff() > 0)) t.child("size").fail("every side must be > 0");
      }
      if (t.has("mesh_edge_length")) s.scene.table.meshEdgeLength = t.child("mesh_edge_length").positive();
      if (t.has("layer_thickness")) s.scene.table.layerThickness = t.child("layer_thickness").positive();
    }
    if (sc.has("robot_material")) readMaterial(sc.child("robot_material"), s.scene.robotMaterial);
    if (sc.has("environment_material")) readMaterial(sc.child("environment_material"), s.scene.environmentMaterial);
  }
  if (top.has("timing")) {
    const Yaml t = top.child("timing");
    t.allowOnly({"tick_rate", "ticks_per_mechanical_step", "ticks_per_frame", "command_latency_ticks"});
    if (t.has("tick_rate")) s.cosim.tickRate = t.child("tick_rate").positive();
    if (t.has("ticks_per_mechanical_step")) s.cosim.ticksPerMechanicalStep = positiveInt(t.child("ticks_per_mechanical_step"));
    if (t.has("ticks_per_frame")) s.cosim.ticksPerFrame = positiveInt(t.child("ticks_per_frame"));
    if (t.has("command_latency_ticks")) {
      const double v = t.child("command_latency_ticks").num();
      if (v < 0 || v != std::floor(v)) t.child("command_latency_ticks").fail("must be a whole number >= 0");
      s.cosim.commandLatencyTicks = static_cast<int>(v);
    }
  }
  if (top.has("actuators")) {
    const Yaml a = top.child("actuators");
    a.allowOnly({"coulomb_friction", "viscous_friction", "adc_noise_counts", "friction_comp_fraction",
                 "friction_comp_band_radps"});
    if (a.has("friction_comp_fraction")) {
      s.cosim.frictionCompFraction = a.child("friction_comp_fraction").num();
      if (!(s.cosim.frictionCompFraction >= 0 && s.cosim.frictionCompFraction <= 1.0))
        a.child("friction_comp_fraction").fail("must be in [0, 1] (more than the friction drives the joint)");
    }
    if (a.has("friction_comp_band_radps")) {
      s.cosim.frictionCompBand = a.child("friction_comp_band_radps").positive();
      // Narrower than the gear model's stiction transition, the compensation would out-push the friction
      // near rest (negative damping).
      if (s.cosim.frictionCompBand < ActuatorParams{}.frictionSmoothing)
        a.child("friction_comp_band_radps").fail("must be at least the gear model's stiction transition (" +
                                                 std::to_string(ActuatorParams{}.frictionSmoothing) + " rad/s)");
    }
    if (a.has("coulomb_friction")) s.cosim.coulombFriction = a.child("coulomb_friction").num();
    if (a.has("viscous_friction")) s.cosim.viscousFriction = a.child("viscous_friction").num();
    if (a.has("adc_noise_counts")) s.cosim.adcNoiseCounts = a.child("adc_noise_counts").num();
    if (s.cosim.coulombFriction < 0 || s.cosim.viscousFriction < 0 || s.cosim.adcNoiseCounts < 0)
      a.fail("friction and noise must be >= 0");
  }
  if (top.has("metrics")) {
    const Yaml y = top.child("metrics");
    y.allowOnly({"start_s"});
    if (y.has("start_s")) {
      s.metricsStart = y.child("start_s").num();
      if (!(s.metricsStart >= 0)) y.child("start_s").fail("must be >= 0");
    }
  }
  if (top.has("disturbances")) {
    top.child("disturbances").forEachListItem([&](const Yaml& y) {
      y.allowOnly({"link", "point", "force", "start", "duration"});
      Disturbance d;
      d.link = y.child("link").str();
      if (y.has("point")) d.point = y.child("point").vec3();
      d.force = y.child("force").vec3();
      d.start = y.child("start").num();
      d.duration = y.child("duration").positive();
      if (d.start < 0) y.child("start").fail("must be >= 0");
      s.scene.disturbances.push_back(d);
    });
  }
  if (top.has("bodies")) {
    top.child("bodies").forEachListItem([&](const Yaml& y) {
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
        p.material = s.scene.environmentMaterial;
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
    });
  }
  if (top.has("sensors")) {
    const Yaml y = top.child("sensors");
    SensorNoise& n = s.cosim.sensors;
    const std::pair<const char*, double*> keys[] = {
        {"force_noise_N", &n.forceN},           {"moment_noise_Nm", &n.momentNm},
        {"force_bias_N", &n.forceBiasN},        {"moment_bias_Nm", &n.momentBiasNm},
        {"accel_noise_mps2", &n.accelMps2},     {"accel_bias_mps2", &n.accelBiasMps2},
        {"gyro_noise_radps", &n.gyroRadps},     {"gyro_bias_radps", &n.gyroBiasRadps}};
    std::vector<std::string> names;
    for (const auto& k : keys) names.emplace_back(k.first);
    y.allowOnlyRange(names);
    for (const auto& k : keys)
      if (y.has(k.first)) {
        *k.second = y.child(k.first).num();
        if (!(*k.second >= 0)) y.child(k.first).fail("must be >= 0 (a standard deviation)");
      }
  }
  if (top.has("controller")) {
    const Yaml c = top.child("controller");
    c.allowOnly({"mode", "bandwidth_hz", "damping_ratio", "kp_max", "kd_max", "contacts", "stabilizer", "friction",
                 "fz_min", "zmp_height_contacts", "free_contacts", "friction_compensation",
                 "contact_timing_offset_s"});
    if (c.has("free_contacts"))
      c.child("free_contacts").forEachListItem([&](const Yaml& y) { s.controller.freeContacts.push_back(y.str()); });
    if (c.has("friction_compensation")) s.controller.frictionCompensation = c.child("friction_compensation").boolean();
    if (c.has("contact_timing_offset_s")) {
      s.controller.contactTimingOffset = c.child("contact_timing_offset_s").num();
      if (std::abs(s.controller.contactTimingOffset) > 1.0) c.child("contact_timing_offset_s").fail("must be within +-1 s");
    }
    if (c.has("friction")) s.controller.friction = c.child("friction").positive();
    if (c.has("fz_min")) {
      s.controller.fzMin = c.child("fz_min").num();
      if (!(s.controller.fzMin >= 0)) c.child("fz_min").fail("must be >= 0");
    }
    if (c.has("zmp_height_contacts"))
      c.child("zmp_height_contacts").forEachListItem([&](const Yaml& y) { s.controller.zmpHeightContacts.push_back(y.str()); });
    if (c.has("mode")) {
      const std::string m = c.child("mode").str();
      if (m == "position") s.controller.mode = DMC_FW_MODE_POSITION;
      else if (m == "damp") s.controller.mode = DMC_FW_MODE_DAMP;
      else if (m == "off") s.controller.mode = DMC_FW_MODE_OFF;
      else if (m == "torque") s.controller.mode = DMC_FW_MODE_CURRENT_TORQUE;
      else if (m == "compliance") { s.controller.mode = DMC_FW_MODE_POSITION; s.controller.compliance = true; }
      else c.child("mode").fail("unknown mode '" + m + "' (known: position, compliance, torque, damp, off)");
    }
    if (c.has("contacts")) {
      s.controller.contacts.clear();
      c.child("contacts").forEachListItem([&](const Yaml& y) { s.controller.contacts.push_back(y.str()); });
    }
    if (c.has("stabilizer")) s.controller.stabilizer = c.child("stabilizer").boolean();
    if (c.has("bandwidth_hz")) s.controller.bandwidthHz = c.child("bandwidth_hz").positive();
    if (c.has("damping_ratio")) s.controller.dampingRatio = c.child("damping_ratio").num();
    if (c.has("kp_max")) s.controller.kpMax = c.child("kp_max").num();
    if (c.has("kd_max")) s.controller.kdMax = c.child("kd_max").num();
    if (s.controller.dampingRatio < 0 || s.controller.kpMax < 0 || s.controller.kdMax < 0)
      c.fail("damping_ratio and gain limits must be >= 0");
  }
  s.cosim.seed = s.seed;
  return s;
}

std::string resolvedScenarioYaml(const Scenario& s) {
  std::ostringstream o;
  o.precision(17);
  auto v3 = [&](const Vec3& v) { o << "[" << v.x() << ", " << v.y() << ", " << v.z() << "]"; };
  auto mat = [&](const ContactMaterialParams& m) {
    o << "{stiffness: " << m.stiffness << ", dissipation: " << m.dissipation << ", static_friction: " << m.staticFriction
      << ", dynamic_friction: " << m.dynamicFriction << ", viscous_friction: " << m.viscousFriction << "}";
  };
  o << "# resolved from " << s.path << "\nformat: 1\nrobot: " << std::filesystem::absolute(s.robot).string()
    << "\nduration: " << s.duration << "\nseed: " << s.seed << "\ninitial_posture: " << s.initialPosture
    << "\ninitial_joints: {";
  for (std::size_t i = 0; i < s.initialJoints.size(); ++i)
    o << (i ? ", " : "") << s.initialJoints[i].first << ": " << s.initialJoints[i].second;
  o << "}\nscene:\n"
    << "  ground: " << (s.scene.ground ? "true" : "false") << "\n  ground_height: " << s.scene.groundHeight
    << "\n  transition_velocity: " << s.scene.transitionVelocity << "\n  table: {enabled: "
    << (s.scene.table.enabled ? "true" : "false") << ", top_center: ";
  v3(s.scene.table.topCenter);
  o << ", size: ";
  v3(s.scene.table.size);
  o << ", mesh_edge_length: " << s.scene.table.meshEdgeLength << ", layer_thickness: " << s.scene.table.layerThickness
    << "}\n  robot_material: ";
  mat(s.scene.robotMaterial);
  o << "\n  environment_material: ";
  mat(s.scene.environmentMaterial);
  o << "\n  sensor_planes: [";
  for (std::size_t i = 0; i < s.scene.sensorPlanes.size(); ++i) {
    o << (i ? ", " : "") << "{sensor: " << s.scene.sensorPlanes[i].sensor << ", radius: " << s.scene.sensorPlanes[i].radius
      << ", outward: ";
    v3(s.scene.sensorPlanes[i].outward);
    o << "}";
  }
  o << "]";
  o << "\nmetrics: {start_s: " << s.metricsStart << "}";
  o << "\ndisturbances:" << (s.scene.disturbances.empty() ? " []" : "");
  for (const auto& d : s.scene.disturbances) {
    o << "\n  - {link: " << d.link << ", point: ";
    v3(d.point);
    o << ", force: ";
    v3(d.force);
    o << ", start: " << d.start << ", duration: " << d.duration << "}";
  }
  o << "\nbodies:" << (s.scene.pendulums.empty() ? " []" : "");
  for (std::size_t k = 0; k < s.scene.pendulums.size(); ++k) {
    const PendulumParams& p = s.scene.pendulums[k];
    o << "\n  - {name: " << p.name << ", type: pendulum, mass: " << p.mass << ", radius: " << p.radius;
    if (k < s.pendulumAim.size() && !s.pendulumAim[k].empty()) {
      o << ", aim: " << s.pendulumAim[k];
    } else {
      o << ", pivot: ";
      v3(p.pivot);
      o << ", axis: ";
      v3(p.axis);
    }
    o << ", length: " << p.length;
    if (p.material) {
      o << ", material: ";
      mat(*p.material);
    }
    o << ", release_angle: " << p.releaseAngle << ", release_time: " << p.releaseTime << "}";
  }
  o << "\ntiming: {tick_rate: " << s.cosim.tickRate << ", ticks_per_mechanical_step: " << s.cosim.ticksPerMechanicalStep
    << ", ticks_per_frame: " << s.cosim.ticksPerFrame << ", command_latency_ticks: " << s.cosim.commandLatencyTicks
    << "}\nactuators: {coulomb_friction: " << s.cosim.coulombFriction << ", viscous_friction: " << s.cosim.viscousFriction
    << ", adc_noise_counts: " << s.cosim.adcNoiseCounts << ", friction_comp_fraction: " << s.cosim.frictionCompFraction
    << ", friction_comp_band_radps: " << s.cosim.frictionCompBand << "}\nsensors: {force_noise_N: " << s.cosim.sensors.forceN
    << ", moment_noise_Nm: " << s.cosim.sensors.momentNm << ", force_bias_N: " << s.cosim.sensors.forceBiasN
    << ", moment_bias_Nm: " << s.cosim.sensors.momentBiasNm << ", accel_noise_mps2: " << s.cosim.sensors.accelMps2
    << ", accel_bias_mps2: " << s.cosim.sensors.accelBiasMps2 << ", gyro_noise_radps: " << s.cosim.sensors.gyroRadps
    << ", gyro_bias_radps: " << s.cosim.sensors.gyroBiasRadps << "}\ncontroller: {mode: "
    << (s.controller.compliance                         ? "compliance"
        : s.controller.mode == DMC_FW_MODE_POSITION       ? "position"
        : s.controller.mode == DMC_FW_MODE_DAMP         ? "damp"
        : s.controller.mode == DMC_FW_MODE_CURRENT_TORQUE ? "torque"
                                                          : "off")
    << ", bandwidth_hz: " << s.controller.bandwidthHz << ", damping_ratio: " << s.controller.dampingRatio
    << ", kp_max: " << s.controller.kpMax << ", kd_max: " << s.controller.kdMax << ", contacts: [";
  for (std::size_t i = 0; i < s.controller.contacts.size(); ++i) o << (i ? ", " : "") << s.controller.contacts[i];
  o << "], stabilizer: " << (s.controller.stabilizer ? "true" : "false") << ", friction: " << s.controller.friction
    << ", fz_min: " << s.controller.fzMin << ", zmp_height_contacts: [";
  for (std::size_t i = 0; i < s.controller.zmpHeightContacts.size(); ++i)
    o << (i ? ", " : "") << s.controller.zmpHeightContacts[i];
  o << "], free_contacts: [";
  for (std::size_t i = 0; i < s.controller.freeContacts.size(); ++i) o << (i ? ", " : "") << s.controller.freeContacts[i];
  o << "], friction_compensation: " << (s.controller.frictionCompensation ? "true" : "false")
    << ", contact_timing_offset_s: " << s.controller.contactTimingOffset << "}\n";
  if (!s.planKeyframes.empty()) o << "plan: {keyframes: " << s.planKeyframes << "}\n";
  if (!s.planFile.empty()) o << "plan: {file: " << s.planFile << "}\n";
  return o.str();
}

}  // namespace dmc::sim
