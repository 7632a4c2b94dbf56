// Running a scenario into a run folder: log.csv (500 Hz, units in the header), scenario.yaml (the resolved
// scenario) and summary.json (key figures).
#pragma once

#include "keyframes.hpp"
#include "scenario.hpp"

#include <cmath>
#include <string>
#include <vector>

namespace dmc::sim {

struct RunSummary {
  double realTimeFactor = 0.0;
  double duration = 0.0;
  bool fell = false;
  std::vector<std::pair<std::string, double>> meanFz;  ///< per named contact: mean true normal force, N
  long framesRejected = 0;
  unsigned faults = 0;  ///< OR of every joint's latched faults at the end
  std::vector<std::pair<std::string, unsigned>> faultedJoints;  ///< joints with latched faults, and which
  double estimationThighFzRms = NAN;  ///< RMS of estimated - true normal force over the estimated planned contacts
  /// The same over the landings only (RunOptions::landingWindow after each planned make of an unsensed
  /// contact); NaN when the run has none.
  double landingThighFzRms = NAN;
  long landingSamples = 0;
  double zmpTrackingRms = NAN;        ///< RMS of measured - modified ZMP (horizontal), m
  double plannedRootDy = NAN, achievedRootDy = NAN;  ///< planned runs: lateral root displacement, m
  double achievedRootDx = 0.0;                        ///< m, true root x at the end minus at the start

  // How well a motion went (the planner's fitness terms; every run, from t = 0):
  /// m: per sensed contact (the hands), the largest horizontal displacement of its frame from where it
  /// was when it became loaded (true force above RunOptions::slipLoadN and, on a planned run, planned in
  /// contact), while it stays loaded; the largest over the hands.
  double handSlip = 0.0;
  std::string handSlipContact;
  double peakContactForce = 0.0;  ///< N, the largest true contact force magnitude, any contact
  std::string peakContactForceContact;
  /// Fraction of frames in which some joint's firmware reported its torque or current limit active.
  double torqueLimitedFraction = 0.0;
  double velocityRatioMax = 0.0;  ///< max over frames and joints of |measured dq| / velocity limit
  double effort = 0.0;            ///< mean over frames of the mean over joints of (tau / effort limit)^2
  double plannedTorqueRatioMax = NAN;  ///< planned runs: the plan's max |tau| / effort limit
};

struct RunOptions {
  std::string outDir;     ///< the run folder (created if needed); empty: no files (an evaluation)
  bool progress = false;  ///< a progress bar on stderr
  /// A plan to run instead of the scenario's plan entry (needs controller.mode torque); its first sample
  /// is the initial posture.
  const PlanTrajectory* plan = nullptr;
  PlanReport planReport;  ///< what is known of `plan` (its torque ratio)
  double slipLoadN = 20.0;  ///< N: a contact carrying more than this is loaded (slip metric)
  bool stopOnFall = false;  ///< end the run at the first frame the robot has fallen
  double landingWindow = 0.5;  ///< s after a planned make of an unsensed contact that counts as its landing
};

/// The scenario's initial posture with its initial_joints applied (names and ranges checked: ModelError
/// naming the file and the key).
VecX initialConfiguration(const Model& m, const Scenario& s);
/// A copy of `s` whose aimed pendulums have their pivot and axis computed for the posture q0.
Scenario resolvePendulumAims(const Model& m, const Scenario& s, const VecX& q0);

/// Runs the scenario; writes the run folder (created if needed). `progress`: a progress bar on stderr.
RunSummary runScenario(const Scenario& s, const std::string& outDir, bool progress);
/// Runs the scenario as `options` say (an in-memory plan, no files).
RunSummary runScenario(const Scenario& s, const RunOptions& options);

}  // namespace dmc::sim
