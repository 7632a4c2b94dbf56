// Heap allocations of the co-simulation's mechanical step, counted by the counting allocator
// (bench/heap_counter.cpp replaces malloc, calloc and realloc in this executable).
//
// Nothing of the default step allocates once every buffer has its size: the firmware, the actuators, the
// analytic contact, the armature and contact-implicit solves, the inverse dynamics at zero acceleration
// (the plant's own RNEA on Simbody's applied forces, Plant::forcesLessBias), the frames' sensors, the
// integrator, the controller, the metrics and the log. Simbody 3.7's own dynamics operators allocate
// temporaries inside every call (its forward dynamics in realize(Acceleration), its inverse dynamics
// calcResidualForceIgnoringConstraints, its body accelerations from udot: work vectors, seen in gdb
// backtraces), which is why the default step calls none of them; the counter is shown to count by them.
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

/// Allocations of one call of Simbody's inverse dynamics at the plant's state (what the default step
/// replaced): more than zero, or the counter would not count.
double simbodyAllocationsPerInverseDynamics(const sim::Plant& p) {
  const SimTK::State& s = p.state();
  const sim::SimbodyTree& t = p.tree();
  t.system.realize(s, SimTK::Stage::Dynamics);
  SimTK::Vector residual(s.getNU()), none;
  const long a0 = bench::heapAllocations();
  const int n = 50;
  for (int k = 0; k < n; ++k)
    t.matter.calcResidualForceIgnoringConstraints(s, t.system.getMobilityForces(s, SimTK::Stage::Dynamics),
                                                  t.system.getRigidBodyForces(s, SimTK::Stage::Dynamics), none, residual);
  return static_cast<double>(bench::heapAllocations() - a0) / n;
}

void expectNoAllocations(const std::string& scenario) {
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
  sim::Plant& plant = simulation.cosim().plant();
  const long a0 = bench::heapAllocations(), reused0 = plant.startsFromSensed(), forces0 = plant.startsFromForces(),
             sensed0 = plant.framesSensedFromForces();
  for (long k = 0; k < steps; ++k) simulation.step();
  const long allocations = bench::heapAllocations() - a0;
  const double reusedPerStep = static_cast<double>(plant.startsFromSensed() - reused0) / steps;
  const double forcesPerStep = static_cast<double>(plant.startsFromForces() - forces0) / steps;
  const double sensedPerStep = static_cast<double>(plant.framesSensedFromForces() - sensed0) / steps;
  const double framesPerStep = 1.0 / 4.0;  // 500 Hz frames, 2 kHz steps
  EXPECT_EQ(reusedPerStep, framesPerStep);        // every frame's step starts from the sensed evaluation
  EXPECT_EQ(forcesPerStep, 1.0 - framesPerStep);  // and every other step from the inverse dynamics
  EXPECT_EQ(sensedPerStep, framesPerStep);        // as every frame's sensors (Plant::sensesFromForces)
  EXPECT_EQ(allocations, 0) << scenario << ": " << static_cast<double>(allocations) / steps << " heap allocations per step";
  const double simbody = simbodyAllocationsPerInverseDynamics(plant);
  EXPECT_GT(simbody, 0.0) << "the counter counts no allocation";
  std::printf("%s: %ld allocations in %ld steps; Simbody's inverse dynamics allocates %.1f times a call\n",
              scenario.c_str(), allocations, steps, simbody);
  std::filesystem::remove_all(dir);
}

}  // namespace

TEST(StepAllocations, APositionControlledStepAllocatesNothing) { expectNoAllocations("sitting.yaml"); }

TEST(StepAllocations, ATorqueControlledStepAllocatesNothing) { expectNoAllocations("sitting_torque.yaml"); }
