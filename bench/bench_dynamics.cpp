// Dynamics core cost per call (ns), on the project's JAXON-class model and, when present, the shared JAXON.
// Reference (Pinocchio, measured on this machine class): RNEA 4.6 us / CRBA 2.4 us at nv = 34,
// 5.2 / 2.8 us at nv = 38, 7.1 / 4.1 us at nv = 50.
#include <dmc/dmc.hpp>
#include <dmc/urdf.hpp>

#include <benchmark/benchmark.h>

#include <filesystem>
#include <random>

namespace {

using namespace dmc;

struct Fixture {
  Model m;
  Data d;
  VecX q, v, a;
  Mat6X J;
  explicit Fixture(const std::string& path) : m(urdf::loadRobot(path)), d(m), J(6, m.nv) {
    std::mt19937_64 rng(1);
    std::normal_distribution<double> n(0.0, 1.0);
    q = randomConfiguration(m, rng);
    v = VecX::NullaryExpr(m.nv, [&] { return n(rng); });
    a = VecX::NullaryExpr(m.nv, [&] { return n(rng); });
  }
};

void BM_Rnea(benchmark::State& st, Fixture* f) {
  for (auto _ : st) benchmark::DoNotOptimize(rnea(f->m, f->d, f->q, f->v, f->a).data());
  st.counters["nv"] = f->m.nv;
}
void BM_Crba(benchmark::State& st, Fixture* f) {
  for (auto _ : st) benchmark::DoNotOptimize(crba(f->m, f->d, f->q).data());
  st.counters["nv"] = f->m.nv;
}
void BM_Gravity(benchmark::State& st, Fixture* f) {
  for (auto _ : st) benchmark::DoNotOptimize(computeGeneralizedGravity(f->m, f->d, f->q).data());
}
void BM_ForwardKinematics(benchmark::State& st, Fixture* f) {
  for (auto _ : st) {
    forwardKinematics(f->m, f->d, f->q, f->v, f->a);
    benchmark::DoNotOptimize(f->d.a.back());
  }
}
void BM_Placements(benchmark::State& st, Fixture* f) {
  for (auto _ : st) {
    forwardKinematics(f->m, f->d, f->q);
    benchmark::DoNotOptimize(f->d.oMi.back());
  }
}
void BM_JointJacobians(benchmark::State& st, Fixture* f) {
  for (auto _ : st) {
    computeJointJacobians(f->m, f->d, f->q);
    benchmark::DoNotOptimize(f->d.J.data());
  }
}
void BM_AllContactFrameJacobians(benchmark::State& st, Fixture* f) {
  // One joint-Jacobian pass plus the 6x nv Jacobian of every contact and sensor frame.
  std::vector<Index> frames;
  for (const auto& c : f->m.contacts) frames.push_back(c.frame);
  for (const auto& s : f->m.forceSensors) frames.push_back(s.frame);
  for (auto _ : st) {
    computeJointJacobians(f->m, f->d, f->q);
    for (Index fr : frames) {
      getFrameJacobian(f->m, f->d, fr, ReferenceFrame::WorldAligned, f->J);
      benchmark::DoNotOptimize(f->J.data());
    }
  }
  st.counters["frames"] = static_cast<double>(frames.size());
}
void BM_EveryFrameJacobian(benchmark::State& st, Fixture* f) {
  const Index n = static_cast<Index>(f->m.frames.size());
  for (auto _ : st) {
    computeJointJacobians(f->m, f->d, f->q);
    for (Index fr = 0; fr < n; ++fr) {
      getFrameJacobian(f->m, f->d, fr, ReferenceFrame::Local, f->J);
      benchmark::DoNotOptimize(f->J.data());
    }
  }
  st.counters["frames"] = n;
}
void BM_FrameJdotV(benchmark::State& st, Fixture* f) {
  const Index fr = f->m.contacts.empty() ? 0 : f->m.contacts.front().frame;
  for (auto _ : st) benchmark::DoNotOptimize(frameJdotV(f->m, f->d, f->q, f->v, fr, ReferenceFrame::WorldAligned));
}
/// The plant's armature step: the tree factor of M plus a rotor-like diagonal, and one solve with it.
void BM_TreeFactor(benchmark::State& st, Fixture* f) {
  MatX M = crba(f->m, f->d, f->q);
  M.diagonal().array() += 0.05;
  for (auto _ : st) {
    benchmark::DoNotOptimize(treeFactor(f->m, f->d, M));
    benchmark::DoNotOptimize(f->d.Mfactor.data());
  }
}
void BM_TreeSolve(benchmark::State& st, Fixture* f) {
  MatX M = crba(f->m, f->d, f->q);
  M.diagonal().array() += 0.05;
  treeFactor(f->m, f->d, M);
  VecX x = f->a;
  for (auto _ : st) {
    x = f->a;  // the same right side each time (solving in place again would grow x without bound)
    treeSolveInPlace(f->m, f->d, x);
    benchmark::DoNotOptimize(x.data());
  }
}
void BM_CenterOfMassAndJacobian(benchmark::State& st, Fixture* f) {
  for (auto _ : st) benchmark::DoNotOptimize(jacobianCenterOfMass(f->m, f->d, f->q).data());
}

void registerAll(const std::string& name, const std::string& path) {
  auto* f = new Fixture(path);  // lives for the whole run
  benchmark::RegisterBenchmark(("RNEA/" + name).c_str(), BM_Rnea, f);
  benchmark::RegisterBenchmark(("CRBA/" + name).c_str(), BM_Crba, f);
  benchmark::RegisterBenchmark(("Gravity/" + name).c_str(), BM_Gravity, f);
  benchmark::RegisterBenchmark(("ForwardKinematicsQ/" + name).c_str(), BM_Placements, f);
  benchmark::RegisterBenchmark(("ForwardKinematicsQVA/" + name).c_str(), BM_ForwardKinematics, f);
  benchmark::RegisterBenchmark(("JointJacobians/" + name).c_str(), BM_JointJacobians, f);
  benchmark::RegisterBenchmark(("ContactFrameJacobians/" + name).c_str(), BM_AllContactFrameJacobians, f);
  benchmark::RegisterBenchmark(("EveryFrameJacobian/" + name).c_str(), BM_EveryFrameJacobian, f);
  benchmark::RegisterBenchmark(("FrameJdotV/" + name).c_str(), BM_FrameJdotV, f);
  benchmark::RegisterBenchmark(("CoMAndJacobian/" + name).c_str(), BM_CenterOfMassAndJacobian, f);
  benchmark::RegisterBenchmark(("TreeFactor/" + name).c_str(), BM_TreeFactor, f);
  benchmark::RegisterBenchmark(("TreeSolve/" + name).c_str(), BM_TreeSolve, f);
}

}  // namespace

int main(int argc, char** argv) {
  const std::string src = DMC_SOURCE_DIR;
  registerAll("dmc_jaxon_nv39", src + "/robots/dmc_jaxon/robot.yaml");
  if (std::filesystem::exists(src + "/../shared/models/jaxon/jaxon_jvrc.urdf"))
    registerAll("jaxon_nv44", src + "/robots/jaxon_jvrc/robot.yaml");
  else
    std::fprintf(stderr, "shared JAXON URDF not found: its benchmarks are not registered\n");
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
