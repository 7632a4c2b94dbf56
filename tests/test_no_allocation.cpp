// Proves that no algorithm allocates once Data exists: every global operator new is counted, and Eigen's own
// runtime check (EIGEN_RUNTIME_NO_MALLOC, compiled in for this test) aborts on any Eigen allocation.
#include "test_support.hpp"

#include <dmc/qp.hpp>

#include "sitting_fixture.hpp"

#include <atomic>
#include <cstdlib>
#include <limits>
#include <new>

namespace {
std::atomic<long> g_allocations{0};
}

void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void* operator new(std::size_t n, std::align_val_t al) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::aligned_alloc(static_cast<std::size_t>(al), (n + static_cast<std::size_t>(al) - 1) & ~(static_cast<std::size_t>(al) - 1))) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n, std::align_val_t al) { return operator new(n, al); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

using namespace dmc;

namespace {
class NoMalloc {
 public:
  NoMalloc() : start_(g_allocations.load()) { Eigen::internal::set_is_malloc_allowed(false); }
  ~NoMalloc() { Eigen::internal::set_is_malloc_allowed(true); }
  long count() const { return g_allocations.load() - start_; }

 private:
  long start_;
};

void runAll(const Model& m) {
  Data d(m);
  std::mt19937_64 rng(1);
  const VecX q = randomConfiguration(m, rng), v = test::randomVector(m.nv, rng), a = test::randomVector(m.nv, rng);
  VecX qn(m.nq), dv(m.nv);
  Mat6X J(6, m.nv);
  std::vector<FrameWrench> fext;
  for (const auto& c : m.contacts) fext.push_back({c.frame, Force(Vec3(1, 2, 300), Vec3(0.1, 0.2, 0.3)), ReferenceFrame::Local});
  if (fext.empty()) fext.push_back({0, Force(Vec3(1, 2, 3), Vec3::Zero()), ReferenceFrame::World});
  const Index f = fext.front().frame;

  // Sanity: the counter works (this allocation must be seen).
  const long before = g_allocations.load();
  { std::vector<int> probe(10); (void)probe; }
  ASSERT_GT(g_allocations.load(), before);

  NoMalloc guard;
  forwardKinematics(m, d, q);
  forwardKinematics(m, d, q, v);
  forwardKinematics(m, d, q, v, a);
  updateFramePlacements(m, d);
  (void)frameVelocity(m, d, f, ReferenceFrame::WorldAligned);
  (void)frameClassicalAcceleration(m, d, f, ReferenceFrame::Local);
  computeJointJacobians(m, d, q);
  for (int r = 0; r < 3; ++r) getFrameJacobian(m, d, f, static_cast<ReferenceFrame>(r), J);
  computeFrameJacobian(m, d, q, f, ReferenceFrame::Local, J);
  (void)frameJdotV(m, d, q, v, f, ReferenceFrame::WorldAligned);
  centerOfMass(m, d, q);
  centerOfMass(m, d, q, v);
  jacobianCenterOfMass(m, d, q);
  crba(m, d, q);
  computeGeneralizedGravity(m, d, q);
  rnea(m, d, q, v, a);
  rnea(m, d, q, v, a, fext);
  integrate(m, q, v, qn);
  difference(m, q, qn, dv);
  (void)kineticEnergy(m, d, q, v);
  (void)potentialEnergy(m, d, q);
  EXPECT_EQ(guard.count(), 0) << "heap allocations inside algorithm calls";
}
}  // namespace

TEST(NoAllocation, DmcJaxon) { runAll(urdf::loadRobot(test::dmcJaxonSide())); }

TEST(NoAllocation, SharedJaxon) {
  DMC_REQUIRE_JAXON();
  runAll(urdf::loadRobot(test::jaxonSide()));
}

// QpSolver::solve / setHessian after construction: cold, warm-started, reused factor, sub-capacity sizes,
// block (sub-matrix) arguments, and every failure path (infeasible, invalid, not positive definite, limit).
TEST(NoAllocation, QpSolve) {
  std::mt19937_64 rng(3);
  const int n = 12, neq = 3, nin = 34;
  MatX B = MatX::Zero(n, n);
  for (int j = 0; j < n; ++j) B.col(j) = test::randomVector(n, rng);
  const MatX H = B.transpose() * B + MatX::Identity(n, n);
  const VecX g = test::randomVector(n, rng, 10.0), x0 = test::randomVector(n, rng);
  MatX Aeq(neq, n), Cin(nin, n);
  for (int j = 0; j < n; ++j) Aeq.col(j) = test::randomVector(neq, rng);
  for (int j = 0; j < n; ++j) Cin.col(j) = test::randomVector(nin, rng);
  Cin.row(nin - 1) = Cin.row(0);  // a duplicated row (dependent-constraint path)
  const VecX beq = Aeq * x0;
  VecX din = Cin * x0;
  for (int i = 0; i < nin; i += 2) din[i] += 0.5;
  MatX CinBad = Cin;  // row 0 negated against its duplicate: c x <= d and c x >= d + 1
  CinBad.row(0) = -Cin.row(nin - 1);
  VecX dinBad = din;
  dinBad[0] = -din[nin - 1] - 1.0;
  VecX gNan = g;
  gNan[3] = std::numeric_limits<double>::quiet_NaN();
  const MatX Hindef = -H;
  QpSolver s(16, 4, 40);
  QpSolver limited(16, 4, 40, [] {
    QpSettings st;
    st.maxIterations = 2;
    return st;
  }());
  VecX x = VecX::Zero(n), xs = VecX::Zero(n - 2), xBad = VecX::Zero(n + 1);
  QpStatus st[12];
  const long before = g_allocations.load();
  { std::vector<int> probe(10); (void)probe; }
  ASSERT_GT(g_allocations.load(), before);

  NoMalloc guard;
  st[0] = s.solve(H, g, Aeq, beq, Cin, din, x);
  s.setWarmStart(true);
  st[1] = s.solve(H, g, Aeq, beq, Cin, din, x);
  st[2] = s.setHessian(H);
  st[3] = s.solve(g, Aeq, beq, Cin, din, x);
  st[4] = s.solve(H.topLeftCorner(n - 2, n - 2), g.head(n - 2), Aeq.topLeftCorner(2, n - 2), beq.head(2),
                  Cin.topLeftCorner(20, n - 2), din.head(20), xs);
  st[5] = s.solve(H, g, Aeq, beq, CinBad, dinBad, x);
  st[6] = s.solve(H, gNan, Aeq, beq, Cin, din, x);
  st[7] = s.solve(H, g, Aeq, beq, Cin, din, xBad);
  st[8] = s.solve(Hindef, g, Aeq, beq, Cin, din, x);
  st[9] = limited.solve(H, g, Aeq, beq, Cin, din, x);
  st[10] = s.solve(H, g, Aeq, beq, Cin, din, x);
  (void)s.equalityMultipliers();
  (void)s.inequalityMultipliers();
  (void)s.activeSet();
  st[11] = s.status();
  const long allocations = guard.count();
  EXPECT_EQ(allocations, 0) << "heap allocations inside QpSolver calls";

  const QpStatus expected[12] = {QpStatus::Optimal,        QpStatus::Optimal,      QpStatus::Optimal,
                                 QpStatus::Optimal,        QpStatus::Optimal,      QpStatus::Infeasible,
                                 QpStatus::InvalidInput,   QpStatus::InvalidInput, QpStatus::NotPositiveDefinite,
                                 QpStatus::IterationLimit, QpStatus::Optimal,      QpStatus::Optimal};
  for (int i = 0; i < 12; ++i) EXPECT_EQ(st[i], expected[i]) << "call " << i << ": " << toString(st[i]);
  EXPECT_GT(s.activeSet().size(), 0);
}

TEST(NoAllocation, OnlineSystemStep) {
  const Model m = urdf::loadRobot(test::dmcJaxonSide());
  const PlanSample plan = staticPlan(m, test::sittingLikeConfiguration(m), test::sittingContacts());
  Measurement meas = test::perfectMeasurement(m, plan);
  OnlineSystemConfig c;
  c.kp.assign(m.numActuated(), 10.0);
  c.kd.assign(m.numActuated(), 1.0);
  OnlineSystem sys(m, c);
  sys.reset(plan.q);
  sys.step(plan, meas);  // first call: nothing left to size
  std::mt19937_64 rng(3);
  NoMalloc guard;
  for (int k = 0; k < 200; ++k) {
    meas.q[k % meas.q.size()] += 1e-4;  // something changes each cycle
    meas.tau[(k * 7) % meas.tau.size()] += 0.5;
    sys.step(plan, meas);
  }
  EXPECT_EQ(guard.count(), 0) << "heap allocations inside OnlineSystem::step";
  EXPECT_EQ(sys.log().distribution, DistributionStatus::Optimal);
  EXPECT_EQ(sys.log().estimation, QpStatus::Optimal);
}
