// Heap allocations of the co-simulation's mechanical step, counted by the counting allocator
// (bench/heap_counter.cpp replaces malloc, calloc and realloc in this executable).
//
// Simbody 3.7's forward-dynamics operator allocates temporaries inside every realize(Acceleration)
// (calcTreeForwardDynamicsOperator's work vectors; seen in gdb backtraces), and its inverse dynamics
// (calcResidualForceIgnoringConstraints) inside every call: the plant cannot avoid that while Simbody
// computes its dynamics. Everything else of a step -- the firmware, the actuators, the analytic contact,
// the armature solve, the integrator, the controller, the metrics and the log -- must allocate nothing
// after the first steps. So the step's count must be exactly what its Simbody evaluations cost: the
// sensors' evaluation at each 500 Hz frame (reused by the step that starts there; by default an inverse
// dynamics, Plant::sensesFromForces, and Simbody's body accelerations from its udot, which allocate
// inside too), and the inverse dynamics of every other step (the default contact-implicit Euler,
// Plant::startsFromForces).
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

/// Allocations of one call of Simbody's body accelerations from given udots (the frame's IMUs under
/// Plant::sensesFromForces), as the plant calls it.
double simbodyAllocationsPerBodyAccelerations(const sim::Plant& p) {
  const SimTK::State& s = p.state();
  const sim::SimbodyTree& t = p.tree();
  t.system.realize(s, SimTK::Stage::Velocity);
  SimTK::Vector udot(s.getNU(), 0.0);
  SimTK::Vector_<SimTK::SpatialVec> a;
  t.matter.calcBodyAccelerationFromUDot(s, udot, a);  // sizes a
  const long a0 = bench::heapAllocations();
  const int n = 50;
  for (int k = 0; k < n; ++k) t.matter.calcBodyAccelerationFromUDot(s, udot, a);
  return static_cast<double>(bench::heapAllocations() - a0) / n;
}

/// Allocations of one call of Simbody's inverse dynamics at the plant's state, as the plant calls it.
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
  sim::Plant& plant = simulation.cosim().plant();
  const long a0 = bench::heapAllocations(), reused0 = plant.startsFromSensed(), forces0 = plant.startsFromForces(),
             sensed0 = plant.framesSensedFromForces();
  for (long k = 0; k < steps; ++k) simulation.step();
  const double perStep = static_cast<double>(bench::heapAllocations() - a0) / steps;
  const double reusedPerStep = static_cast<double>(plant.startsFromSensed() - reused0) / steps;
  const double forcesPerStep = static_cast<double>(plant.startsFromForces() - forces0) / steps;
  const double sensedPerStep = static_cast<double>(plant.framesSensedFromForces() - sensed0) / steps;
  const double perRealization = simbodyAllocationsPerRealization(plant);
  const double perInverse = simbodyAllocationsPerInverseDynamics(plant);
  const double perBodyAccelerations = simbodyAllocationsPerBodyAccelerations(plant);
  const double framesPerStep = 1.0 / 4.0;  // 500 Hz frames, 2 kHz steps
  EXPECT_EQ(reusedPerStep, framesPerStep);  // every frame's step starts from the sensed evaluation
  EXPECT_EQ(forcesPerStep, 1.0 - framesPerStep);  // and every other step from Simbody's inverse dynamics
  EXPECT_EQ(sensedPerStep, framesPerStep);        // as every frame's sensors (Plant::sensesFromForces)
  // Simbody's evaluations per step: the frames' sensed evaluations (inverse dynamics, or a realization),
  // the inverse dynamics of the steps that do not start from them, and a realization for each step that
  // does neither.
  const double evaluations = plant.evaluationsPerStep();
  const double realizations = evaluations + framesPerStep - reusedPerStep - forcesPerStep - sensedPerStep;
  const double simbody = realizations * perRealization + (forcesPerStep + sensedPerStep) * perInverse +
                         sensedPerStep * perBodyAccelerations;
  std::printf("%s: %.2f allocations per step; Simbody's realizations %.2f each, inverse dynamics %.2f each, "
              "body accelerations %.2f each: "
              "%.2f per step (%.2f reused, %.2f from forces, %.2f frames sensed from forces)\n",
              scenario.c_str(), perStep, perRealization, perInverse, perBodyAccelerations, simbody, reusedPerStep, forcesPerStep, sensedPerStep);
  EXPECT_NEAR(perStep, simbody, 0.01) << "an allocation per step outside Simbody's dynamics";
  std::filesystem::remove_all(dir);
}

}  // namespace

TEST(StepAllocations, APositionControlledStepAllocatesOnlyInsideSimbody) { expectOnlySimbodysAllocations("sitting.yaml"); }

TEST(StepAllocations, ATorqueControlledStepAllocatesOnlyInsideSimbody) {
  expectOnlySimbodysAllocations("sitting_torque.yaml");
}
