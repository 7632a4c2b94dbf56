// Heap allocations of the co-simulation's mechanical step, counted by the counting allocator
// (bench/heap_counter.cpp replaces malloc, calloc and realloc in this executable).
//
// Simbody 3.7's forward-dynamics operator allocates temporaries inside every realize(Acceleration)
// (calcTreeForwardDynamicsOperator's work vectors; seen in gdb backtraces): the plant cannot avoid that
// while Simbody integrates it. Everything else of a step -- the firmware, the actuators, the analytic
// contact, the armature solve, the integrator, the controller, the metrics and the log -- must allocate
// nothing after the first steps. So the step's count must be exactly what its Simbody realizations cost:
// three Runge-Kutta stages per step, and one more at each 500 Hz frame for the sensors' accelerations,
// less one for each step that starts from the frame's sensed evaluation (reuse_sensed_dynamics).
#include "heap_counter.hpp"
#include "recorder.hpp"
#include "run.hpp"
#include "simulation.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

using namespace dmc;

namespace {

/// Allocations of one Simbody realization from Dynamics to Acceleration at the plant's state.
double simbodyAllocationsPerRealization(sim::Plant& p) {
  VecX tau = VecX::Zero(p.model().numActuated());
  p.setJointTorques(tau);
  p.udot();  // warm
  const long a0 = bench::heapAllocations();
  const int n = 50;
  for (int k = 0; k < n; ++k) {
    p.setJointTorques(tau);  // invalidates Dynamics: the next udot() realizes Dynamics and Acceleration
    p.udot();
  }
  return static_cast<double>(bench::heapAllocations() - a0) / n;
}

void expectOnlySimbodysAllocations(const std::string& scenario) {
  const sim::Scenario s = sim::loadScenario(std::string(DMC_SOURCE_DIR) + "/scenarios/" + scenario);
  const std::shared_ptr<const sim::Robot> robot = sim::Robot::load(s.robot);
  const sim::PreparedRun run = sim::prepareRun(*robot, s);
  sim::Simulation simulation(run, sim::MetricsOptions{}, false);
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("dmc_alloc_" + scenario);
  std::filesystem::create_directories(dir);
  sim::Recorder recorder(simulation, (dir / "log.csv").string());
  simulation.setFrameObserver(&recorder);
  for (int k = 0; k < 200; ++k) simulation.step();  // 0.1 s: every buffer has its size
  const long steps = 400;                          // 0.2 s, 100 frames
  const long a0 = bench::heapAllocations(), reused0 = simulation.cosim().plant().startsFromSensed();
  for (long k = 0; k < steps; ++k) simulation.step();
  const double perStep = static_cast<double>(bench::heapAllocations() - a0) / steps;
  const double reusedPerStep = static_cast<double>(simulation.cosim().plant().startsFromSensed() - reused0) / steps;
  const double perRealization = simbodyAllocationsPerRealization(simulation.cosim().plant());
  const double framesPerStep = 1.0 / 4.0;  // 500 Hz frames, 2 kHz steps
  EXPECT_EQ(reusedPerStep, framesPerStep);  // every frame's step starts from the sensed evaluation
  // Simbody evaluations per step: the default contact-implicit Euler's one, plus the frames' sensed ones,
  // less those the frame steps reuse.
  const double evaluations = simulation.cosim().plant().evaluationsPerStep();
  const double simbody = (evaluations + framesPerStep - reusedPerStep) * perRealization;
  std::printf("%s: %.2f allocations per step; Simbody's realizations %.2f each, %.2f per step (%.2f reused)\n",
              scenario.c_str(), perStep, perRealization, simbody, reusedPerStep);
  EXPECT_NEAR(perStep, simbody, 0.01) << "an allocation per step outside Simbody's forward dynamics";
  std::filesystem::remove_all(dir);
}

}  // namespace

TEST(StepAllocations, APositionControlledStepAllocatesOnlyInsideSimbody) { expectOnlySimbodysAllocations("sitting.yaml"); }

TEST(StepAllocations, ATorqueControlledStepAllocatesOnlyInsideSimbody) {
  expectOnlySimbodysAllocations("sitting_torque.yaml");
}
