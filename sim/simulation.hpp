// A run as a pipeline of owned stages (sim/run.hpp puts them together):
//   Robot (sim/robot.hpp)    loaded once, shared;
//   PreparedRun              every input of a run read and checked before the first step: the plan (from
//                            the scenario's keyframes or plan file, or given), the names the scenario uses,
//                            the initial configuration and the aimed pendulums;
//   Simulation               the co-simulation (plant, actuators, firmware bus), the controller layer and the
//                            metrics; steps and detects falls, prints nothing, opens no file;
//   Recorder (recorder.hpp)  log.csv, from the frames the Simulation passes on;
//   RunOutcome + MotionMetrics (metrics.hpp): what the run reports.
#pragma once

#include "cosim.hpp"
#include "keyframes.hpp"
#include "metrics.hpp"
#include "robot.hpp"
#include "scenario.hpp"

#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace dmc::sim {

class OnlineLayer;

/// A run ready to start. Nothing is read or looked up by name once a Simulation runs it.
struct PreparedRun {
  const Robot* robot = nullptr;  ///< kept by the caller
  /// The scenario with its pendulum aims resolved (what the run folder's scenario.yaml records).
  Scenario scenario;
  VecX q0;               ///< the initial configuration (a plan's first sample)
  bool planned = false;  ///< follows a time-varying plan under the online system
  PlanTrajectory plan;   ///< planned runs
  /// The keyframe motion `plan` came from (scenario plan.keyframes), for the cycle feedback; else empty.
  std::optional<KeyframeMotion> motion;
  VecX motionQ0;  ///< the configuration `motion` was planned from (the initial posture)
  PlanReport planReport;  ///< what is known of `plan` (its torque ratio)
};

/// The scenario's initial posture with its initial_joints applied (names and ranges checked: ConfigError
/// naming the file and the key).
VecX initialConfiguration(const Model& m, const Scenario& s);
/// A copy of `s` whose aimed pendulums have their pivot and axis computed for the posture q0 (ConfigError
/// naming the file and the key).
Scenario resolvePendulumAims(const Model& m, const Scenario& s, const VecX& q0);
/// Reads the scenario's plan (unless `plan` is given: it replaces the scenario's, needs controller.mode
/// torque, and its first sample is the initial posture; `planReport` is what is known of it) and checks
/// every name against the robot: ConfigError naming the scenario file and the key.
PreparedRun prepareRun(const Robot& robot, const Scenario& s, const PlanTrajectory* plan = nullptr,
                       const PlanReport& planReport = {});

/// What became of a run (its motion's figures are MotionMetrics).
struct RunOutcome {
  double realTimeFactor = 0.0;  ///< simulated / wall-clock seconds (the caller's measure)
  double duration = 0.0;        ///< s simulated
  bool fell = false;            ///< the pelvis dropped 15 cm or tilted more than 45 degrees at some step
  long framesRejected = 0;
  unsigned faults = 0;  ///< OR of every joint's latched faults at the end
  std::vector<std::pair<std::string, unsigned>> faultedJoints;  ///< joints with latched faults, and which
  double plannedRootDy = NAN, achievedRootDy = NAN;  ///< planned runs: lateral root displacement (world), m
  double achievedRootDx = 0.0;                        ///< m, true root x at the end minus at the start
  double plannedTorqueRatioMax = NAN;                 ///< planned runs: the plan's max |tau| / effort limit
};

/// Receives every frame (the Recorder).
class FrameObserver {
 public:
  virtual ~FrameObserver() = default;
  virtual void frame(const Frame& f) = 0;
};

class Simulation {
 public:
  /// Builds the plant, actuators and firmware at run.q0 and the controller layer the scenario names: the
  /// online system (planned, or on the static plan of q0 in mode torque), the compliance baseline or the
  /// posture hold. `run` is kept by the caller. `stopOnFall`: the run is finished at the first fall.
  Simulation(const PreparedRun& run, const MetricsOptions& metrics, bool stopOnFall);
  ~Simulation();

  /// Every frame is passed on to `o` (kept by the caller; nullptr: none) after the metrics have it.
  void setFrameObserver(FrameObserver* o) { observer_ = o; }
  /// Advances one mechanical step.
  void step();
  /// All of the scenario's steps done, or stopped at a fall.
  bool finished() const { return stopped_ || done_ >= steps_; }
  long stepsDone() const { return done_; }
  long steps() const { return steps_; }  ///< the scenario's duration in mechanical steps
  double time() const { return cs_.time(); }
  bool fell() const { return fell_; }

  const PreparedRun& run() const { return run_; }
  Cosim& cosim() { return cs_; }
  const Cosim& cosim() const { return cs_; }
  const OnlineLayer* online() const { return online_; }
  /// The outcome so far (realTimeFactor is left to the caller, who measures the wall clock).
  RunOutcome outcome() const;
  MotionMetrics metrics() const { return metrics_.values(); }

 private:
  /// The layer Cosim calls: the controller, then the frame's readers.
  class Tap : public WholeBodyLayer {
   public:
    explicit Tap(Simulation& s) : s_(s) {}
    void update(double t, const std::vector<dmc_fw_state_frame>& joints, const SensorReadings& seen,
                std::vector<dmc_fw_command>& commands) override;

   private:
    Simulation& s_;
  };

  const PreparedRun& run_;
  const Model& m_;
  Cosim cs_;
  const OnlineLayer* online_ = nullptr;  ///< set by layer_'s initialization (declared before it)
  std::unique_ptr<WholeBodyLayer> layer_;
  Metrics metrics_;
  Tap tap_;
  FrameObserver* observer_ = nullptr;
  Data d_;
  VecX q_, v_;
  long steps_ = 0, done_ = 0;
  bool fell_ = false, stopOnFall_ = false, stopped_ = false;
};

}  // namespace dmc::sim
