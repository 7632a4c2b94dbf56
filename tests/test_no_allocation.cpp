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
  std::vector<Force> bodyWrenches(static_cast<std::size_t>(m.nbodies), Force(Vec3(1, 2, 30), Vec3(0.1, 0.2, 0.3)));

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
  for (int r = 0; r < 3; ++r) rneaBodyWrenches(m, d, q, v, a, bodyWrenches.data(), static_cast<ReferenceFrame>(r));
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

// Damped least squares in both of its spaces (fewer coordinates than task rows, and more), converging and
// step-limited, with workspaces sized at construction and by an earlier call.
TEST(NoAllocation, InverseKinematics) {
  const Model m = urdf::loadRobot(test::dmcJaxonSide());
  Data d(m);
  const Index rpalm = m.frameId("rarm_palm"), lpalm = m.frameId("larm_palm");
  const Index chest = m.bodyId("CHEST_LINK2");
  const std::vector<Index> rarm = chainDofs(m, rpalm, chest), larm = chainDofs(m, lpalm, chest);
  std::vector<Index> arms = rarm, wrist(rarm.begin(), rarm.begin() + 4);
  arms.insert(arms.end(), larm.begin(), larm.end());
  const VecX q0 = neutral(m);
  forwardKinematics(m, d, q0);
  updateFramePlacements(m, d);
  std::vector<IkTask> one(1), two(2);
  one[0].frame = rpalm;
  one[0].target = d.oMf[rpalm];
  one[0].target.p += Vec3(0.05, -0.03, 0.04);  // reachable
  two[0] = one[0];
  two[1].frame = lpalm;
  two[1].target = d.oMf[lpalm];
  two[1].target.p += Vec3(0, 2.0, 0);           // out of reach: every step limited
  IkWorkspace wsOne(m, one.size(), rarm.size()), wsTwo(m, two.size(), arms.size()), wsWrist(m, 1, wrist.size()), lazy;
  VecX q = q0;
  (void)inverseKinematics(m, d, lazy, q, one, rarm);  // sizes `lazy`
  IkResult r[4];
  const long before = g_allocations.load();
  { std::vector<int> probe(10); (void)probe; }
  ASSERT_GT(g_allocations.load(), before);

  NoMalloc guard;
  q = q0;
  r[0] = inverseKinematics(m, d, wsOne, q, one, rarm, 200, 1e-8);   // 8 coordinates, 6 rows
  q = q0;
  r[1] = inverseKinematics(m, d, wsTwo, q, two, arms, 50);          // 16 coordinates, 12 rows
  q = q0;
  r[2] = inverseKinematics(m, d, wsWrist, q, one, wrist, 50);       // 4 coordinates, 6 rows
  q = q0;
  r[3] = inverseKinematics(m, d, lazy, q, one, rarm, 200, 1e-8);
  EXPECT_EQ(guard.count(), 0) << "heap allocations inside inverseKinematics";

  EXPECT_TRUE(r[0].converged);
  EXPECT_FALSE(r[1].converged);
  EXPECT_EQ(r[1].iterations, 50);
  EXPECT_FALSE(r[2].converged);  // four joints cannot reach a full placement
  EXPECT_GT(r[2].iterations, 0);
  EXPECT_TRUE(r[3].converged);
  EXPECT_EQ(r[3].iterations, r[0].iterations);
}

namespace {
OnlineSystemConfig gains(const Model& m) {
  OnlineSystemConfig c;
  c.kp.assign(m.numActuated(), 10.0);
  c.kd.assign(m.numActuated(), 1.0);
  return c;
}

/// The sitting robot of OnlineSystemStep, stepped once on its perfect measurement (nothing left to size).
struct SittingSystem {
  SittingSystem() {
    sys.reset(plan.q);
    sys.step(plan, meas);
  }
  const Model m = urdf::loadRobot(test::dmcJaxonSide());
  PlanSample plan = staticPlan(m, test::sittingLikeConfiguration(m), test::sittingContacts());
  Measurement meas = test::perfectMeasurement(m, plan);
  OnlineSystem sys{m, gains(m)};
};

bool finite(const std::vector<JointCommand>& cmd) {
  for (const JointCommand& c : cmd)
    if (!std::isfinite(c.qRef) || !std::isfinite(c.dqRef) || !std::isfinite(c.tauRef)) return false;
  return true;
}
}  // namespace

// With and without the contact detection (its gate reads the odometry).
TEST(NoAllocation, OnlineSystemStep) {
  const Model m = urdf::loadRobot(test::dmcJaxonSide());
  const PlanSample plan = staticPlan(m, test::sittingLikeConfiguration(m), test::sittingContacts());
  for (bool detect : {false, true}) {
    Measurement meas = test::perfectMeasurement(m, plan);
    OnlineSystemConfig c;
    c.kp.assign(m.numActuated(), 10.0);
    c.kd.assign(m.numActuated(), 1.0);
    c.detection.enabled = detect;
    OnlineSystem sys(m, c);
    sys.reset(plan.q);
    sys.step(plan, meas);  // first call: nothing left to size
    NoMalloc guard;
    for (int k = 0; k < 200; ++k) {
      meas.q[k % meas.q.size()] += 1e-4;  // something changes each cycle
      meas.tau[(k * 7) % meas.tau.size()] += 0.5;
      sys.step(plan, meas);
    }
    EXPECT_EQ(guard.count(), 0) << "heap allocations inside OnlineSystem::step, detection " << detect;
    EXPECT_EQ(sys.log().distribution, DistributionStatus::Optimal);
    EXPECT_EQ(sys.log().estimation, QpStatus::Optimal);
  }
}

// A NaN in a force sensor, in one joint's angle, rate and torque, and in the IMU, every other cycle: the
// held-sample path and its recovery, each bad cycle seen taking that path.
TEST(NoAllocation, OnlineSystemStepWithNaNMeasurements) {
  SittingSystem s;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Measurement bad = s.meas;
  bad.forceSensors[0][2] = nan;
  bad.q[4] = bad.dq[4] = bad.tau[4] = nan;
  bad.accel[2] = nan;
  int badSteps = 0, pathTaken = 0, goodSteps = 0, recovered = 0, finiteCommands = 0;
  NoMalloc guard;
  for (int k = 0; k < 100; ++k) {
    const bool isBad = k % 2 == 0;
    const std::vector<JointCommand>& cmd = s.sys.step(s.plan, isBad ? bad : s.meas);
    const OnlineSystemLog& L = s.sys.log();
    finiteCommands += finite(cmd) ? 1 : 0;
    if (isBad) {
      ++badSteps;
      pathTaken += L.nonFiniteForceSensors == 1 && L.heldJointSamples == 3 && L.imuSkipped &&
                   L.estimation == QpStatus::InvalidInput && !L.zmpValid;
    } else {
      ++goodSteps;
      recovered += L.nonFiniteForceSensors == 0 && L.heldJointSamples == 0 && !L.imuSkipped &&
                   L.estimation == QpStatus::Optimal && L.zmpValid;
    }
  }
  EXPECT_EQ(guard.count(), 0) << "heap allocations inside OnlineSystem::step with NaN measurements";
  EXPECT_EQ(pathTaken, badSteps) << "not every bad cycle took the NaN path";
  EXPECT_EQ(recovered, goodSteps);
  EXPECT_EQ(finiteCommands, 100);
}

namespace {
struct StepCount {
  long allocations;
  int withStatus;  ///< steps whose distribution ended with the status asked for
};

/// 100 steps under the allocation guard, a joint torque nudged each step so that no two are alike.
StepCount stepCounting(SittingSystem& s, DistributionStatus status) {
  StepCount c{0, 0};
  NoMalloc guard;
  for (int k = 0; k < 100; ++k) {
    s.meas.tau[(k * 7) % s.meas.tau.size()] += 0.5;
    s.sys.step(s.plan, s.meas);
    c.withStatus += s.sys.log().distribution == status;
  }
  c.allocations = guard.count();
  return c;
}
}  // namespace

// The distribution's relaxed path: both thighs breaking (f_max 50 N) cannot carry their share, so the ZMP
// and force rows of the QP cannot hold with the hands alone and are relaxed.
TEST(NoAllocation, OnlineSystemStepWithTheDistributionRelaxed) {
  SittingSystem s;
  for (const char* thigh : {"rleg_thigh_back", "lleg_thigh_back"}) s.plan.contacts[s.m.contactId(thigh)].fzMax = 50.0;
  const StepCount c = stepCounting(s, DistributionStatus::MomentRelaxed);
  EXPECT_EQ(c.allocations, 0) << "heap allocations inside OnlineSystem::step on the relaxed distribution";
  EXPECT_EQ(c.withStatus, 100);
}

// The distribution's fallback: a breaking thigh (f_max 10 N) planned with a 50 N tangential force that
// friction cannot carry even at f_max, so no QP solution exists and the clipped plan is sent.
TEST(NoAllocation, OnlineSystemStepWithTheDistributionFallingBack) {
  SittingSystem s;
  PlanContact& thigh = s.plan.contacts[s.m.contactId("rleg_thigh_back")];
  thigh.fzMax = 10.0;
  thigh.wrench[0] = 50.0;
  const StepCount c = stepCounting(s, DistributionStatus::Fallback);
  EXPECT_EQ(c.allocations, 0) << "heap allocations inside OnlineSystem::step on the distribution's fallback";
  EXPECT_EQ(c.withStatus, 100);
}

// A refused plan sample (a NaN joint rate) every other step, the last accepted one held; and a plan whose
// contacts carry no force (no reference ZMP: the last valid one held, or at first the reference CoM's).
TEST(NoAllocation, OnlineSystemStepWithRefusedAndUnloadedPlans) {
  SittingSystem s;
  PlanSample bad = s.plan;
  bad.v[6] = std::numeric_limits<double>::quiet_NaN();  // a joint rate
  PlanSample unloaded = s.plan;
  for (PlanContact& c : unloaded.contacts) c.wrench.setZero();
  int refused = 0, held = 0;
  NoMalloc guard;
  for (int k = 0; k < 100; ++k) {
    s.meas.tau[(k * 7) % s.meas.tau.size()] += 0.5;
    const bool isBad = k % 2 == 0;
    s.sys.step(isBad ? bad : (k % 4 == 1 ? unloaded : s.plan), s.meas);
    refused += isBad && s.sys.log().planRefused;
    held += k % 4 == 1 && !s.sys.log().zmpRefValid;
  }
  EXPECT_EQ(guard.count(), 0) << "heap allocations inside OnlineSystem::step on refused or unloaded plans";
  EXPECT_EQ(refused, 50);
  EXPECT_EQ(held, 25);
  EXPECT_EQ(s.sys.log().planRefusals, 50);
}
