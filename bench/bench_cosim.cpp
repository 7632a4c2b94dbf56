// Real-time factor of the co-simulation: one 0.5 ms mechanical step of the default sitting scenario
// (Simbody plant with contacts, 33 actuators, 33 firmware instances at 40 kHz, frames at 500 Hz).
#include "posture.hpp"
#include "posture_hold.hpp"
#include "run.hpp"

#include <dmc/crba.hpp>
#include <dmc/urdf.hpp>

#include <benchmark/benchmark.h>

namespace {

void BM_CosimMechanicalStep(benchmark::State& st, const std::string& scenario) {
  const dmc::sim::Scenario s = dmc::sim::loadScenario(scenario);
  const dmc::Model m = dmc::urdf::loadRobot(s.robot);
  dmc::sim::Cosim cs(m, dmc::urdf::resolveUrdfPath(s.robot), s.scene, s.cosim);
  const dmc::VecX q0 = dmc::sim::sittingConfiguration(m, s.scene.table);
  cs.reset(q0, dmc::VecX::Zero(m.nv));
  dmc::sim::PostureHold wb(m, q0, s.controller);
  for (int k = 0; k < 1000; ++k) cs.step(wb);  // settle on the table first (0.5 s)
  for (auto _ : st) cs.step(wb);
  const double h = s.cosim.ticksPerMechanicalStep / s.cosim.tickRate;
  st.counters["sim_s_per_step"] = h;
  // Simulated seconds per wall second: the real-time factor.
  st.counters["real_time_factor"] = benchmark::Counter(h * static_cast<double>(st.iterations()), benchmark::Counter::kIsRate);
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::RegisterBenchmark("CosimStep/sitting_dmc_jaxon", BM_CosimMechanicalStep,
                               std::string(DMC_SOURCE_DIR) + "/scenarios/sitting.yaml")
      ->Unit(benchmark::kMicrosecond)->MinTime(3.0);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
