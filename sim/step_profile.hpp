// Where a mechanical step's wall time goes: an exclusive per-stage clock for the co-simulation, switched
// on by handing a StepProfile to Cosim (bench/dmc_bench_cosim prints it as a table). Stages nest -- the
// whole-body layer runs inside the tick loop, the contact force inside Simbody's realization -- and each
// stage's time excludes the stages opened inside it, so the column sums to the step.
//
// Off (a null profile), a scope costs one pointer test; on, two steady_clock reads.
#pragma once

#include <array>
#include <chrono>

namespace dmc::sim {

class StepProfile {
 public:
  enum Stage : int {
    Other,            ///< the loop itself and anything not in a named stage
    Firmware,         ///< 40 kHz: encoder, ADC, firmware tick, electrical model, torque average
    BusAndSensors,    ///< state frames over the wire, F/T and IMU sampling
    WholeBody,        ///< the controller layer (online system, compliance or posture hold)
    Kinematics,       ///< Simbody realize Position + Velocity (per Runge-Kutta stage)
    Contact,          ///< the contact force evaluation (analytic element, or Simbody's tracker + generators)
    Forces,           ///< the rest of Simbody's Dynamics stage (mobility forces; gravity on its forward-dynamics paths)
    ForwardDynamics,  ///< Simbody realize Acceleration (articulated-body solve), or forcesLessBias (f - c)
    Armature,         ///< the reflected rotor inertia solve (mass matrix + Cholesky)
    Integrator,       ///< Runge-Kutta combination, state checks, step acceptance
    Truth,            ///< the simulator's truth for metrics and log: contacts, sensors, kinematics
    Log,              ///< log rows
    kCount
  };
  static const char* name(int s) {
    static const char* names[kCount] = {"other",          "firmware",   "bus+sensors", "whole-body", "kinematics",
                                        "contact",        "forces",     "fwd dynamics", "armature",  "integrator",
                                        "truth+metrics",  "log"};
    return names[s];
  }

  void clear() { *this = StepProfile(); }
  /// Seconds spent exclusively in each stage since the last clear().
  const std::array<double, kCount>& seconds() const { return seconds_; }
  long steps = 0;  ///< mechanical steps counted (the caller's)

  void push(Stage s) {
    const auto now = Clock::now();
    seconds_[current_] += std::chrono::duration<double>(now - since_).count();
    stack_[depth_ < kDepth ? depth_ : kDepth - 1] = current_;
    ++depth_;
    current_ = s;
    since_ = now;
  }
  void pop() {
    const auto now = Clock::now();
    seconds_[current_] += std::chrono::duration<double>(now - since_).count();
    if (depth_ > 0) --depth_;
    current_ = depth_ < kDepth ? stack_[depth_] : Other;
    since_ = now;
  }
  /// Starts the clock of the outermost stage (Other) now.
  void start() { since_ = Clock::now(); }

 private:
  using Clock = std::chrono::steady_clock;
  static constexpr int kDepth = 8;
  std::array<double, kCount> seconds_{};
  std::array<int, kDepth> stack_{};
  int depth_ = 0, current_ = Other;
  Clock::time_point since_ = Clock::now();
};

/// Times the enclosing block as `stage` when `p` is non-null.
class StageScope {
 public:
  StageScope(StepProfile* p, StepProfile::Stage s) : p_(p) {
    if (p_) p_->push(s);
  }
  ~StageScope() {
    if (p_) p_->pop();
  }
  StageScope(const StageScope&) = delete;
  StageScope& operator=(const StageScope&) = delete;

 private:
  StepProfile* p_;
};

}  // namespace dmc::sim
