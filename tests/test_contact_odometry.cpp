// Contact odometry (dmc::ContactOdometry, issue 16) against a walker whose truth is known exactly: two
// point contacts that step in turn, each landing off its plan. The reference is the truth itself; the
// estimate anchored on the plan (what the online system uses) is checked to be wrong, so that the
// odometry's agreement is not a coincidence of the scene.
#include "test_support.hpp"

#include <dmc/contact_odometry.hpp>

#include <gtest/gtest.h>

#include <array>
#include <random>

using namespace dmc;

namespace {

/// The walker: root position r (world), contact k at r + h[k] by kinematics; a closed contact stays at its
/// world position p[k] (no slip); plan[k] is where the plan put it.
struct Walker {
  Vec3 r = Vec3(0.1, 0, 0.8);
  std::array<Vec3, 2> h{Vec3(-0.1, 0, -0.8), Vec3(0.1, 0, -0.8)};
  std::array<Vec3, 2> p{}, plan{};
  std::array<bool, 2> closed{true, true};
  Walker() {
    for (int k = 0; k < 2; ++k) p[k] = plan[k] = r + h[k];
  }
  /// The root estimate anchored on the plan: the closed contacts where the plan put them (mean offset).
  Vec3 planAnchored() const {
    Vec3 s = Vec3::Zero();
    int n = 0;
    for (int k = 0; k < 2; ++k)
      if (closed[k]) s += plan[k] - h[k], ++n;
    return s / n;
  }
};

/// One period: the odometry fed the contact positions at the plan-anchored estimate.
void feed(ContactOdometry& o, const Walker& w, const Vec3& estimate) {
  o.update([&](std::size_t k) -> Vec3 { return estimate + w.h[k]; }, [&](std::size_t k) { return w.closed[k]; });
}

}  // namespace

// Ten steps, each 0-2 cm longer than planned (the robot drifts ahead of its plan): the odometry's root is the
// true root to rounding at every period, while the estimate anchored on the plan is blind to the drift (it
// reads the root where the plan's contacts put it) and falls behind by the mean of the contacts' summed
// overshoots.
TEST(ContactOdometry, FollowsTheTrueRootWhereThePlanAnchoredEstimateFallsBehind) {
  Walker w;
  ContactOdometry odo(2);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> landing(0.0, 0.02);
  double worstOdometry = 0, planLag = 0;
  auto period = [&] {
    const Vec3 est = w.planAnchored();
    feed(odo, w, est);
    test::keepWorst(worstOdometry, (est + odo.offset() - w.r).norm());
    planLag = (est - w.r).norm();
  };
  period();
  for (int step = 0; step < 10; ++step) {
    const int k = step % 2, other = 1 - k;
    w.closed[k] = false;
    period();
    for (int i = 0; i < 10; ++i) {  // the root moves 1 cm a period over the planted contact
      w.r.x() += 0.01;
      w.h[other] = w.p[other] - w.r;
      period();
    }
    w.plan[k] += Vec3(0.2, 0, 0);                  // the plan's step
    w.p[k] += Vec3(0.2 + landing(rng), 0, 0);  // the robot's: the same step from where it is, overshot
    w.h[k] = w.p[k] - w.r;
    w.closed[k] = true;
    period();
  }
  EXPECT_LT(worstOdometry, 1e-12);
  EXPECT_GT(planLag, 0.03);  // ten overshoots of 1 cm mean, five on each contact
}

// With no contact closed (a flight phase, or every contact released) the offset is held, a landing is
// anchored with it, and reset() returns to the estimate's frame.
TEST(ContactOdometry, HoldsItsOffsetWithoutContactAndResets) {
  ContactOdometry odo(2);
  bool closed[2] = {true, false};
  Vec3 pos[2] = {Vec3(1, 0, 0), Vec3(2, 0, 0)};
  auto step = [&] { odo.update([&](std::size_t k) { return pos[k]; }, [&](std::size_t k) { return closed[k]; }); };
  step();
  EXPECT_TRUE(odo.anchored(0));
  EXPECT_FALSE(odo.anchored(1));
  pos[0].x() = 0.95;  // the estimate now sees contact 0 5 cm short of where it touched down
  step();
  EXPECT_NEAR(odo.offset().x(), 0.05, 1e-15);
  closed[0] = false;  // flight
  pos[0].x() = 0.0;
  step();
  EXPECT_NEAR(odo.offset().x(), 0.05, 1e-15);
  EXPECT_FALSE(odo.anchored(0));
  closed[1] = true;  // lands: anchored with the held offset
  step();
  EXPECT_NEAR(odo.anchor(1).x(), 2.05, 1e-15);
  EXPECT_NEAR(odo.offset().x(), 0.05, 1e-15);
  odo.reset();
  EXPECT_TRUE(odo.offset().isZero(0.0));
  EXPECT_FALSE(odo.anchored(1));
}
