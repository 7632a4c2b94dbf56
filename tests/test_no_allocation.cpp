// Proves that no algorithm allocates once Data exists: every global operator new is counted, and Eigen's own
// runtime check (EIGEN_RUNTIME_NO_MALLOC, compiled in for this test) aborts on any Eigen allocation.
#include "test_support.hpp"

#include <atomic>
#include <cstdlib>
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
