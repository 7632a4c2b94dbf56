// Running a scenario: load the robot -> prepare (read and check every input) -> simulate -> record (the
// run folder: log.csv at 500 Hz with units in the header, scenario.yaml, plan.csv, summary.json) ->
// summarize. The stages are sim/robot.hpp, sim/simulation.hpp, sim/recorder.hpp and sim/metrics.hpp.
#pragma once

#include "keyframes.hpp"
#include "metrics.hpp"
#include "robot.hpp"
#include "scenario.hpp"
#include "simulation.hpp"

#include <functional>
#include <string>

namespace dmc::sim {

/// What a run reports: its outcome and its motion's figures.
struct RunSummary : RunOutcome, MotionMetrics {};

/// Where a run is, after each mechanical step (a progress display's input).
struct RunProgress {
  long step = 0, steps = 0;  ///< mechanical steps done, of the scenario's
  double simTime = 0.0;      ///< s simulated
  double wallTime = 0.0;     ///< s of wall clock since the first step
};

struct RunOptions {
  std::string outDir;    ///< the run folder (created if needed); empty: no files (an evaluation)
  bool writeLog = true;  ///< with outDir: log.csv too (false: the run folder without it)
  /// Called after every mechanical step (dmc-cosim's progress bar); empty: none.
  std::function<void(const RunProgress&)> progress;
  /// A plan to run instead of the scenario's plan entry (needs controller.mode torque); its first sample
  /// is the initial posture.
  const PlanTrajectory* plan = nullptr;
  PlanReport planReport;  ///< what is known of `plan` (its torque ratio)
  double slipLoadN = 20.0;  ///< N: a contact carrying more than this is loaded (slip metric)
  bool stopOnFall = false;  ///< end the run at the first frame the robot has fallen
  double landingWindow = 0.5;  ///< s after a planned make of an unsensed contact that counts as its landing
};

/// Runs the scenario with a robot loaded once (`robot` must be the scenario's).
RunSummary runScenario(const Robot& robot, const Scenario& s, const RunOptions& options);
/// Loads the scenario's robot and runs it.
RunSummary runScenario(const Scenario& s, const RunOptions& options);
/// Runs the scenario into a run folder (no progress display: that is RunOptions::progress, a callback,
/// so that the simulation itself prints nothing).
RunSummary runScenario(const Scenario& s, const std::string& outDir);

}  // namespace dmc::sim
