#include "run.hpp"

#include "recorder.hpp"

#include <chrono>
#include <memory>
#include <stdexcept>

namespace dmc::sim {
namespace {

/// Steps `sim` to its end; returns the wall-clock seconds it took.
double simulate(Simulation& sim, const std::function<void(const RunProgress&)>& progress) {
  const auto start = std::chrono::steady_clock::now();
  auto wall = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  while (!sim.finished()) {
    sim.step();
    if (progress) progress({sim.stepsDone(), sim.steps(), sim.time(), wall()});
  }
  return wall();
}

}  // namespace

RunSummary runScenario(const Robot& robot, const Scenario& s, const RunOptions& o) {
  const PreparedRun run = prepareRun(robot, s, o.plan, o.planReport);
  MetricsOptions mo;
  mo.slipLoadN = o.slipLoadN;
  mo.start = s.metricsStart;
  mo.landingWindow = o.landingWindow;
  Simulation sim(run, mo, o.stopOnFall);
  std::unique_ptr<Recorder> recorder;
  if (!o.outDir.empty()) {
    writeRunInputs(o.outDir, run);
    if (o.writeLog) recorder = std::make_unique<Recorder>(sim, o.outDir + "/log.csv");
    sim.setFrameObserver(recorder.get());
  }
  const double wall = simulate(sim, o.progress);
  if (recorder) recorder->close();  // a log cut short by a full disk is an error, not a shorter run
  RunSummary r;
  static_cast<RunOutcome&>(r) = sim.outcome();
  static_cast<MotionMetrics&>(r) = sim.metrics();
  r.realTimeFactor = wall > 0 ? r.duration / wall : 0.0;
  if (!o.outDir.empty()) writeSummaryJson(o.outDir + "/summary.json", run, r);
  return r;
}

RunSummary runScenario(const Scenario& s, const RunOptions& options) {
  const std::shared_ptr<const Robot> robot = Robot::load(s.robot);
  return runScenario(*robot, s, options);
}

RunSummary runScenario(const Scenario& s, const std::string& outDir) {
  RunOptions o;
  o.outDir = outDir;
  return runScenario(s, o);
}

}  // namespace dmc::sim
