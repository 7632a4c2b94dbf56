// Scenario files (YAML, format 1; scenarios/sitting.yaml is the reference): robot, scene, timing,
// actuators, initial posture, controller, duration, seed. Unknown keys and bad values are errors
// (dmc::ConfigError) that name the file and the key.
#pragma once

#include "cosim.hpp"

#include <dmc/online_system.hpp>

#include <string>
#include <vector>

namespace dmc::sim {

/// The posture controller of the default scenarios: every joint holds its initial angle in one firmware
/// mode, with P/D chosen per joint for a closed-loop bandwidth and damping ratio on that joint's own
/// inertia (mass-matrix diagonal at the initial posture plus the reflected rotor inertia), capped.
/// In mode CURRENT_TORQUE ("torque") the whole-body layer is dmc::OnlineSystem on a static plan of the
/// initial posture with `contacts` in contact, and these gains are its (low) P/D.
struct ControllerSettings {
  int mode = DMC_FW_MODE_POSITION;
  std::vector<std::string> contacts{"rarm_palm", "larm_palm", "rleg_thigh_back", "lleg_thigh_back"};
  bool stabilizer = true;
  /// Mode "compliance": POSITION joints with the damping-control baseline on the sensed contacts.
  bool compliance = false;
  double friction = 0.5;                     ///< the distribution's friction pyramid
  double fzMin = 5.0;                        ///< N: a planned contact keeps at least this
  std::vector<std::string> zmpHeightContacts;  ///< empty: the paper's rule (the thighs)
  double bandwidthHz = 8.0;
  double dampingRatio = 0.8;
  double kpMax = 4000.0;  ///< A/rad
  double kdMax = 200.0;   ///< A/(rad/s)
  /// Sensed contacts outside the support that may be hit (the impact experiment's hand). Mode
  /// "compliance" puts them under its damping control with a zero force target.
  std::vector<std::string> freeContacts;
  /// CURRENT_TORQUE: the firmware adds its gear-friction feed-forward (dmc_fw friction compensation).
  bool frictionCompensation = false;
  /// s: the controller learns of every planned contact change this much later (> 0: the robot's contacts
  /// come early for it; < 0: late) -- the contact-timing error of experiment C.
  double contactTimingOffset = 0.0;
  /// A keyframe plan's task-level feedback (sim/cycle_feedback.hpp): before each cycle, this fraction of
  /// the pelvis' error (x, y; from the robot's own sensing) is corrected by the cycle's pelvis shift and
  /// hand steps. 0: off. Ignored by plans without cycles (a plan file, the planner's plan).
  double cycleFeedbackGain = 0.0;
  /// The pelvis the cycle feedback measures: true, by contact odometry (contacts anchored where they touched
  /// down); false, the online system's estimate (anchored where the plan put them; sessions 10-11).
  bool cycleFeedbackOdometry = true;
  /// CURRENT_TORQUE: the unsensed contacts' estimator (scenario key controller.estimator: root_force_weight,
  /// root_moment_weight, joint_weight, force_regularization, moment_regularization, coriolis), whether its
  /// regularization pulls towards the plan's wrench (plan_prior) rather than towards zero, and the low-pass
  /// stages on its differentiated gyro and their cutoff (gyro_derivative_stages, gyro_derivative_cutoff_hz:
  /// OnlineSystemConfig::gyroDerivativeStages, gyroDerivativeCutoffHz).
  ContactWrenchEstimatorConfig estimator;
  bool estimatorPlanPrior = true;
  int gyroDerivativeStages = OnlineSystemConfig{}.gyroDerivativeStages;
  double gyroDerivativeCutoffHz = OnlineSystemConfig{}.gyroDerivativeCutoffHz;
  /// CURRENT_TORQUE: dmc::ContactDetectionConfig (scenario key controller.contact_detection: enabled,
  /// on_force_N, off_force_N, on_samples, off_samples, max_gap_m).
  ContactDetectionConfig detection;
  /// CURRENT_TORQUE: the model-error estimate, dmc::ComOffsetConfig (scenario key controller.com_offset:
  /// rate_per_s, max_m; absent: the library's default, on at 0.5 /s; rate 0: off).
  ComOffsetConfig comOffset;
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
  /// summary.json's estimation and ZMP statistics start here (after the landing transient), s.
  double metricsStart = 1.0;
  /// Joint angles set on top of the named posture (rad), in file order.
  std::vector<std::pair<std::string, double>> initialJoints;
  /// Per pendulum: the force sensor it is aimed at ("" when its pivot is given). Aiming places the pivot
  /// and swing axis so that the mass, at the lowest point of its swing, touches the sensor plane at the
  /// sensor origin moving along the plane's inward normal, for the initial posture.
  std::vector<std::string> pendulumAim;
  /// A time-varying plan for the torque-controlled layer: a keyframe motion file (sim/keyframes.hpp) or a
  /// plan file (sim/plan.hpp), absolute paths; both empty: the static plan of the initial posture. A plan
  /// file's first sample is the initial posture.
  std::string planKeyframes, planFile;
};

/// `overrides` are "key.path=value" edits applied to the file's YAML before it is read, e.g.
/// "bodies.0.release_angle=0.3" (list items by index); a path through a missing list item is an error.
Scenario loadScenario(const std::string& path, const std::vector<std::string>& overrides = {});
/// The scenario with every value explicit (what a run used), as YAML.
std::string resolvedScenarioYaml(const Scenario& s);

}  // namespace dmc::sim
