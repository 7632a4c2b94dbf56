// Scenario files (YAML, format 1; scenarios/sitting.yaml is the reference): robot, scene, timing,
// actuators, initial posture, controller, duration, seed. Unknown keys and bad values are errors that
// name the file and the key.
#pragma once

#include "cosim.hpp"

#include <string>

namespace dmc::sim {

struct ControllerSettings {
  int mode = DMC_FW_MODE_POSITION;  ///< firmware mode held by every joint
  double kp = 2000.0;               ///< A/rad
  double kd = 40.0;                 ///< A/(rad/s)
};

struct Scenario {
  std::string path;       ///< the file it was read from
  std::string robot;      ///< side file, absolute
  double duration = 10.0;
  std::uint64_t seed = 1;
  std::string initialPosture = "sitting";
  SceneParams scene;
  CosimParams cosim;
  ControllerSettings controller;
};

Scenario loadScenario(const std::string& path);
/// The scenario with every value explicit (what a run used), as YAML.
std::string resolvedScenarioYaml(const Scenario& s);

}  // namespace dmc::sim
