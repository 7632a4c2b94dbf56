// Hand-made motions as keyframes, turned into a dynamically consistent plan for dmc::OnlineSystem.
//
// A motion file (YAML, format 1; motions/sideways.yaml is the reference) lists keyframes. Each gives, as
// displacements from the initial posture in world axes (m): the root position, and the position of any
// contact frame that is placed by inverse kinematics (the hands: their arm joints from the chest out move,
// orientation kept); joint-angle offsets (rad) for joints no placed contact drives; planned joint-torque
// offsets (N m, the plan's own torque trajectory added to the inverse dynamics'); and the contacts in contact
// from this keyframe to the next. Omitted fields keep the previous keyframe's values. Between keyframes
// every value follows a minimum-jerk (quintic) profile, so q, v and a are smooth and the motion rests at
// each keyframe.
//
// `setup` keyframes play once; `cycle` keyframes then play `cycles` times, their displacements relative to
// where the previous cycle ended and their times relative to the cycle's start.
//
// The plan: at every sample (dt), the arms' inverse kinematics; v and a by central differences; the wrench
// the contacts must supply from the inverse dynamics' root rows; spread over the contacts in contact in
// proportion to a load share that ramps over `ramp_s` before a contact breaks and after it makes; then
// f_z, n_x, n_y distributed (WrenchDistributor) so that the ZMP is the motion's; planned joint torques
// tau = ID(q, v, a) - J^T w + offsets are checked against the joint limits (the report).
#pragma once

#include "plan.hpp"

#include <dmc/model.hpp>

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace dmc::sim {

struct Keyframe {
  double t = 0.0;  ///< s from the motion's start
  Vec3 root = Vec3::Zero();
  std::vector<std::pair<std::string, Vec3>> placed;   ///< contact name, displacement
  std::vector<std::pair<std::string, double>> joints; ///< joint name, angle offset
  std::vector<std::pair<std::string, double>> tau;    ///< joint name, torque offset
  std::vector<std::string> contacts;                  ///< in contact until the next keyframe
  int cycle = -1;  ///< the cycle it belongs to (0 ..), -1 for the setup
};

struct KeyframeMotion {
  std::string path;
  double dt = 0.002;
  double rampS = 0.25;
  double friction = 0.5;  ///< the planned wrenches' friction pyramid (as the online distributor's)
  std::vector<std::string> placedContacts;  ///< contacts placed by inverse kinematics (every keyframe's keys)
  std::vector<Keyframe> keyframes;          ///< setup and cycles flattened, absolute displacements
};

/// A motion file read and parsed once, for many edited copies (the planner's candidates: one template,
/// thousands of edits). Copies share the parsed file, which no method changes, so any number of threads
/// may use one template (or its copies) at once. Errors (dmc::ConfigError) name the file and the key.
class MotionTemplate {
 public:
  MotionTemplate() = default;  ///< empty: assign a loaded one before use
  /// Reads and parses the file (errors: missing, unreadable, YAML syntax).
  static MotionTemplate load(const std::string& path);
  const std::string& path() const;
  /// The motion with "key.path=value" edits applied first (as dmc-cosim --set), in order.
  KeyframeMotion withEdits(const std::vector<std::string>& edits = {}) const;
  /// The edited file as YAML text (a standalone motion file, without comments).
  std::string yamlWithEdits(const std::vector<std::string>& edits) const;
  /// The number at a key path of the unedited file ("cycles", "cycle.0.root.1"), if there is one.
  std::optional<double> number(const std::string& keyPath) const;
  /// Whether the unedited file has a key path ("cycle").
  bool has(const std::string& keyPath) const;

 private:
  struct Parsed;  // the YAML tree, opaque here (no yaml-cpp in this header)
  std::shared_ptr<const Parsed> parsed_;
};

/// Reads a motion file, with "key.path=value" edits applied first (as dmc-cosim --set; the planner's
/// candidates). Errors (dmc::ConfigError) name the file and the key. One read: MotionTemplate::load(path)
/// .withEdits(edits); many edits of one file: load the template once.
KeyframeMotion loadKeyframeMotion(const std::string& path, const std::vector<std::string>& edits = {});

struct PlanReport {
  double ikMaxError = 0.0;          ///< m (weighted), worst sample
  double torqueRatioMax = 0.0;      ///< max over samples and joints of |tau| / effort limit
  std::string torqueRatioJoint;     ///< where
  int distributionNotOptimal = 0;   ///< samples whose wrenches needed the relaxed / fallback distribution
  double plannedRootDisplacementY = 0.0;  ///< m, last sample minus first
};

/// The plan of `motion` from the initial configuration q0 (names checked against the model; a motion the
/// robot cannot follow -- a joint out of its range, no contact carrying it: ConfigError naming the motion
/// file and the key or instant).
PlanTrajectory planFromKeyframes(const Model& m, const KeyframeMotion& motion, const VecX& q0, PlanReport* report = nullptr);

}  // namespace dmc::sim
