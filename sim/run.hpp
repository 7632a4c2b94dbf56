// Running a scenario into a run folder: log.csv (500 Hz, units in the header), scenario.yaml (the resolved
// scenario) and summary.json (key figures).
#pragma once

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
  double zmpTrackingRms = NAN;        ///< RMS of measured - modified ZMP (horizontal), m
  double plannedRootDy = NAN, achievedRootDy = NAN;  ///< planned runs: lateral root displacement, m
};

/// The scenario's initial posture with its initial_joints applied (names and ranges checked: ModelError
/// naming the file and the key).
VecX initialConfiguration(const Model& m, const Scenario& s);
/// A copy of `s` whose aimed pendulums have their pivot and axis computed for the posture q0.
Scenario resolvePendulumAims(const Model& m, const Scenario& s, const VecX& q0);

/// Runs the scenario; writes the run folder (created if needed). `progress`: a progress bar on stderr.
RunSummary runScenario(const Scenario& s, const std::string& outDir, bool progress);

}  // namespace dmc::sim
