// Real-time factor of the co-simulation, and where a mechanical step's time goes.
//
// Each benchmark is one whole run as dmc-cosim makes it -- the Simbody plant with contacts, the actuators,
// every joint's firmware at 40 kHz, the controller layer at 500 Hz, the metrics and log.csv (into a
// temporary folder) -- timed per 0.5 ms mechanical step after a 0.5 s settle on the table:
//   sitting         scenarios/sitting.yaml (POSITION posture hold, the default scenario);
//   sitting_torque  scenarios/sitting_torque.yaml (CURRENT_TORQUE under the online system).
// Each in both contact paths, in the same run (absolute times differ between machines, ratios do not):
//   analytic  the plant's analytic sphere contact (sim/contact_force.hpp), the armature factored once
//             per step (along the tree), each frame step started from the sensors' evaluation, and the
//             contact-implicit Euler (one evaluation a step, sim/plant_implicit.cpp): the defaults;
//   mesh      the previous path: Simbody's contact tracker against a triangle mesh of the table, the
//             armature factored at every Runge-Kutta stage, a fresh evaluation at every frame step, the
//             force sensors read from Simbody's reactions of massless plates welded at them, a welded
//             body for each link on a fixed joint. What
//             is not selectable (the log's formatter, the actuator's cached constants, the tree factor)
//             speeds both paths, so the ratio understates the gain;
//   ros2, rk3 the defaults with the second-order Rosenbrock method (implicit in the same terms, two
//             evaluations a step) and with Kutta's explicit third-order method (three; session 14's default).
// Counters: real_time_factor (simulated s per wall s, timed without the profile), us_<stage> (exclusive wall
// time per step of each stage of sim/step_profile.hpp, over the 2,000 steps that follow the timed ones),
// allocations_per_step (every heap allocation inside the timed steps). The per-stage table is printed
// after the benchmarks. --timed_steps=N times exactly N steps a benchmark in one run (for callgrind's
// instruction counts, tools/experiments/step_instructions.py), instead of at least 2 s.
#include "heap_counter.hpp"
#include "recorder.hpp"
#include "run.hpp"
#include "simulation.hpp"
#include "step_profile.hpp"

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <unistd.h>
#include <vector>

namespace {

using dmc::sim::StepProfile;

std::map<std::string, StepProfile>& profiles() {
  static std::map<std::string, StepProfile> p;
  return p;
}

/// The plant's numerics of each path (scenario `plant:` edits).
std::vector<std::string> pathEdits(const std::string& path) {
  if (path == "mesh")
    return {"plant.contact=mesh", "plant.armature_solve=stage", "plant.reuse_sensed_dynamics=false", "plant.integrator=rk3",
            "plant.sensor_plates=true", "plant.merge_fixed_links=false"};
  std::vector<std::string> e = {"plant.contact=analytic", "plant.armature_solve=step", "plant.reuse_sensed_dynamics=true"};
  if (path != "analytic") e.push_back("plant.integrator=" + path);
  return e;
}

constexpr long kProfiledSteps = 2000;  ///< 1 s of simulated time for the per-stage table

/// One timed step: a function of its own, so that callgrind can count the timed steps' instructions alone
/// (tools/experiments/step_instructions.py toggles its collection on this name).
[[gnu::noinline]] void timedStep(dmc::sim::Simulation& sim) { sim.step(); }

void BM_CosimStep(benchmark::State& st, const std::string& label, const std::string& scenario, const std::string& path) {
  std::vector<std::string> edits = pathEdits(path);
  edits.push_back("duration=60");
  const dmc::sim::Scenario s = dmc::sim::loadScenario(scenario, edits);
  const std::shared_ptr<const dmc::sim::Robot> robot = dmc::sim::Robot::load(s.robot);
  const dmc::sim::PreparedRun run = dmc::sim::prepareRun(*robot, s);
  dmc::sim::Simulation sim(run, dmc::sim::MetricsOptions{}, false);
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("dmc_bench_cosim_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  dmc::sim::Recorder recorder(sim, (dir / "log.csv").string());
  sim.setFrameObserver(&recorder);
  for (int k = 0; k < 1000; ++k) sim.step();  // settle on the table first (0.5 s)
  const long alloc0 = dmc::bench::heapAllocations();
  for (auto _ : st) {  // the step as dmc-cosim runs it: no profile
    if (sim.finished()) st.SkipWithError("the scenario ended inside the timing");
    timedStep(sim);
  }
  const long allocs = dmc::bench::heapAllocations() - alloc0;
  // Then the per-stage table from the next second of the same run. Its scopes read the clock about 70
  // times a step, so its column sums to a little more than the unprofiled step above.
  StepProfile profile;
  sim.cosim().setProfile(&profile);
  profile.start();
  for (; profile.steps < kProfiledSteps && !sim.finished(); ++profile.steps) sim.step();
  sim.cosim().setProfile(nullptr);
  std::filesystem::remove_all(dir);
  if (profile.steps < kProfiledSteps) {  // no table from a short profile
    st.SkipWithError("the scenario ended inside the profiled steps");
    return;
  }
  const double h = s.cosim.ticksPerMechanicalStep / s.cosim.tickRate;
  st.counters["sim_s_per_step"] = h;
  // Simulated seconds per wall second: the real-time factor.
  st.counters["real_time_factor"] = benchmark::Counter(h * static_cast<double>(st.iterations()), benchmark::Counter::kIsRate);
  st.counters["allocations_per_step"] = static_cast<double>(allocs) / static_cast<double>(st.iterations());
  for (int i = 0; i < StepProfile::kCount; ++i)
    st.counters[std::string("us_") + StepProfile::name(i)] = 1e6 * profile.seconds()[i] / static_cast<double>(profile.steps);
  profiles()[label] = profile;
}

/// The per-stage table: microseconds per mechanical step, one column per benchmark (the last repetition).
void printTable() {
  const auto& p = profiles();
  if (p.empty()) return;
  std::printf("\nPer-stage wall time of one mechanical step, us (exclusive; sim/step_profile.hpp)\n%-14s", "stage");
  for (const auto& [name, prof] : p) std::printf(" %16.16s", name.c_str());
  std::printf("\n");
  std::map<std::string, double> total;
  for (int i = 0; i < StepProfile::kCount; ++i) {
    std::printf("%-14s", StepProfile::name(i));
    for (const auto& [name, prof] : p) {
      const double us = 1e6 * prof.seconds()[i] / static_cast<double>(prof.steps);
      total[name] += us;
      std::printf(" %16.1f", us);
    }
    std::printf("\n");
  }
  std::printf("%-14s", "total");
  for (const auto& [name, prof] : p) std::printf(" %16.1f", total[name]);
  std::printf("\n");
}

/// --timed_steps=N (taken out of argv): exactly N timed steps a benchmark, in one run of it, instead of
/// google-benchmark's 2 s (which runs the setup, settle and profile once per trial count it tries). For
/// counting instructions under callgrind (step_instructions.py), where time means nothing. 0: not given.
long takeTimedSteps(int& argc, char** argv) {
  long steps = 0;
  int out = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i], flag = "--timed_steps=";
    if (a.compare(0, flag.size(), flag) != 0) {
      argv[out++] = argv[i];
      continue;
    }
    char* end = nullptr;
    steps = std::strtol(a.c_str() + flag.size(), &end, 10);
    if (*end != '\0' || steps <= 0) {
      std::fprintf(stderr, "dmc_bench_cosim: %s: the number of timed steps must be a positive integer\n", a.c_str());
      std::exit(2);
    }
  }
  argc = out;
  return steps;
}

}  // namespace

int main(int argc, char** argv) {
  const long timedSteps = takeTimedSteps(argc, argv);
  const std::string dir = std::string(DMC_SOURCE_DIR) + "/scenarios/";
  for (const char* scenario : {"sitting", "sitting_torque"})
    for (const char* contact : {"analytic", "mesh", "ros2", "rk3"}) {
      auto* b = benchmark::RegisterBenchmark((std::string("CosimStep/") + scenario + "/" + contact).c_str(), BM_CosimStep,
                                             std::string(scenario) + "/" + contact, dir + scenario + ".yaml", std::string(contact))
                    ->Unit(benchmark::kMicrosecond);
      if (timedSteps > 0) b->Iterations(timedSteps);
      else b->MinTime(2.0);
    }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  printTable();
  return 0;
}
