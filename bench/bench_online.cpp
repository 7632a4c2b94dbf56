// The 500 Hz whole-body step for the JAXON-class model with 4 contacts (2 sensed hands, 2 estimated
// thighs): the whole OnlineSystem::step with its median and 99th percentile, each stage's share, and the
// distribution QP and the estimation alone. Inputs: a sitting robot's static plan and the measurements of
// a perfect robot, perturbed every cycle (noise on angles, torques, F/T and IMU) so no cycle repeats.
// allocations_per_step counts every malloc inside the timed steps (heap_counter.cpp).
#include "../tests/sitting_fixture.hpp"

#include <dmc/urdf.hpp>

#include "heap_counter.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <random>

namespace {
using namespace dmc;

struct Fixture {
  Model m = urdf::loadRobot(std::string(DMC_SOURCE_DIR) + "/robots/dmc_jaxon/robot.yaml");
  PlanSample plan = staticPlan(m, test::sittingLikeConfiguration(m), test::sittingContacts());
  Measurement base = test::perfectMeasurement(m, plan);
};
const Fixture& fixture() {
  static const Fixture f;
  return f;
}

void perturb(const Measurement& base, Measurement& meas, std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  for (int i = 0; i < meas.q.size(); ++i) {
    meas.q[i] = base.q[i] + 2e-4 * n(rng);
    meas.dq[i] = 5e-3 * n(rng);
    meas.tau[i] = base.tau[i] + 1.0 * n(rng);
  }
  for (std::size_t k = 0; k < meas.forceSensors.size(); ++k)
    for (int i = 0; i < 6; ++i) meas.forceSensors[k][i] = base.forceSensors[k][i] + (i < 3 ? 1.0 : 0.05) * n(rng);
  for (int i = 0; i < 3; ++i) {
    meas.accel[i] = base.accel[i] + 0.02 * n(rng);
    meas.gyro[i] = 0.002 * n(rng);
  }
}

void BM_OnlineStep(benchmark::State& st) {
  const Fixture& f = fixture();
  OnlineSystemConfig c;
  c.kp.assign(f.m.numActuated(), 10.0);
  c.kd.assign(f.m.numActuated(), 1.0);
  OnlineSystem sys(f.m, c);
  sys.reset(f.plan.q);
  Measurement meas = f.base;
  std::mt19937_64 rng(1);
  std::vector<double> times;
  times.reserve(1 << 20);
  double stages[5] = {0, 0, 0, 0, 0};
  long allocations = 0;  // inside the timed step only
  {  // the counter must see an allocation, or a zero below would mean nothing
    const long a = bench::heapAllocations();
    std::vector<double> probe(8);
    benchmark::DoNotOptimize(probe.data());
    if (bench::heapAllocations() == a) st.SkipWithError("the heap counter does not count allocations");
  }
  for (int k = 0; k < 200; ++k) {  // warm up the filters
    perturb(f.base, meas, rng);
    sys.step(f.plan, meas);
  }
  for (auto _ : st) {
    st.PauseTiming();
    perturb(f.base, meas, rng);
    st.ResumeTiming();
    const long a0 = bench::heapAllocations();
    const auto t0 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(sys.step(f.plan, meas).data());
    const auto t1 = std::chrono::steady_clock::now();
    allocations += bench::heapAllocations() - a0;
    if (times.size() < times.capacity()) times.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    const OnlineSystemLog& L = sys.log();
    stages[0] += L.tEstimate;
    stages[1] += L.tEstimation;
    stages[2] += L.tStabilizer;
    stages[3] += L.tDistribution;
    stages[4] += L.tTorque;
  }
  std::sort(times.begin(), times.end());
  const double n = static_cast<double>(st.iterations());
  st.counters["p50_us"] = times[times.size() / 2];
  st.counters["p99_us"] = times[static_cast<std::size_t>(0.99 * (times.size() - 1))];
  const char* names[5] = {"state_us", "estimation_us", "zmp_stabilizer_us", "distribution_us", "torque_us"};
  for (int i = 0; i < 5; ++i) st.counters[names[i]] = 1e6 * stages[i] / n;
  st.counters["allocations_per_step"] = static_cast<double>(allocations) / n;
}
BENCHMARK(BM_OnlineStep)->Unit(benchmark::kMicrosecond)->MinTime(2.0);

void BM_DistributionQp(benchmark::State& st) {
  const Fixture& f = fixture();
  Data d(f.m);
  forwardKinematics(f.m, d, f.plan.q);
  updateFramePlacements(f.m, d);
  std::vector<DistributionContact> dc;
  Vec3 zmp = Vec3::Zero();
  double fz = 0;
  for (std::size_t k = 0; k < f.m.contacts.size(); ++k) {
    if (!f.plan.contacts[k].inContact) continue;
    DistributionContact c;
    c.placement = d.oMf[f.m.contacts[k].frame];
    c.reference = f.plan.contacts[k].wrench;
    c.sizeX = f.m.contacts[k].size_x;
    c.sizeY = f.m.contacts[k].size_y;
    c.fzMin = 5.0;
    dc.push_back(c);
    zmp += c.placement.p * c.reference[2];
    fz += c.reference[2];
  }
  zmp /= fz;
  WrenchDistributor dist(static_cast<int>(dc.size()));
  std::vector<Vec6> out(dc.size());
  long k = 0;
  for (auto _ : st) {
    const Vec3 target = zmp + Vec3(0.02 * std::sin(0.01 * k), 0.01 * std::cos(0.013 * k), 0.0);  // a moving target
    benchmark::DoNotOptimize(dist.solve(dc.data(), static_cast<int>(dc.size()), target, out.data()));
    ++k;
  }
  st.counters["variables"] = 3.0 * static_cast<double>(dc.size());
  st.counters["iterations"] = dist.iterations();
}
BENCHMARK(BM_DistributionQp)->Unit(benchmark::kMicrosecond)->MinTime(1.0);

void BM_Estimation(benchmark::State& st) {
  const Fixture& f = fixture();
  std::vector<EstimatedContact> est;
  for (const char* c : {"rleg_thigh_back", "lleg_thigh_back"}) {
    const ContactSurface& cs = f.m.contacts[f.m.contactId(c)];
    est.push_back({cs.frame, cs.size_x, cs.size_y, 0.8, 5000.0});
  }
  std::vector<Index> sensors;
  for (const auto& s : f.m.forceSensors) sensors.push_back(s.frame);
  ContactWrenchEstimator e(f.m, est, sensors);
  VecX tau = VecX::Zero(f.m.nv), zero = VecX::Zero(f.m.nv);
  tau.tail(f.m.numActuated()) = f.base.tau;
  const bool active[2] = {true, true};
  Vec6 out[2];
  for (auto _ : st) benchmark::DoNotOptimize(e.estimate(f.plan.q, zero, zero, tau, f.base.forceSensors.data(), active, out));
}
BENCHMARK(BM_Estimation)->Unit(benchmark::kMicrosecond)->MinTime(1.0);

}  // namespace

BENCHMARK_MAIN();
