// dmc's mass matrix, gravity and inverse dynamics (with external wrenches) against Simbody, an independent
// implementation built directly from the same URDF (sim/urdf_simbody.cpp: one Simbody body per link, Welds
// for fixed joints, so not even the fixed-joint merging is shared).
#include "test_support.hpp"

#include "dynamics_check.hpp"

#include <cmath>
#include <limits>

using namespace dmc;

namespace {
constexpr double kTol = 1e-9;
constexpr int kSamples = 100;

void expectAgrees(const Model& m, const std::string& urdf) {
  const auto r = sim::checkDynamicsAgainstSimbody(m, urdf, kSamples, 42);
  EXPECT_EQ(r.samples, kSamples);
  EXPECT_TRUE(r.finite());
  EXPECT_LE(r.massMatrix, kTol);
  EXPECT_LE(r.gravity, kTol);
  EXPECT_LE(r.inverseDynamics, kTol);
  ::testing::Test::RecordProperty("worst_relative_error", std::to_string(r.worst()));
}
}  // namespace

TEST(DynamicsVsSimbody, DmcJaxon) { expectAgrees(urdf::loadRobot(test::dmcJaxonSide()), test::dmcJaxonUrdf()); }

TEST(DynamicsVsSimbody, SharedJaxon) {
  DMC_REQUIRE_JAXON();
  expectAgrees(urdf::loadRobot(test::jaxonSide()), test::jaxonUrdf());
}

TEST(DynamicsVsSimbody, MixedJointTypesFloatingAndFixedBase) {
  const std::string f = test::sourcePath("tests/data/mixed_joints.urdf");
  expectAgrees(urdf::loadUrdf(f), f);
  expectAgrees(urdf::loadUrdf(f, {JointType::Fixed}), f);
}

TEST(DynamicsVsSimbody, DetectsAWrongModel) {
  // The comparison must be able to fail: 1 % more mass on one thigh is far outside the tolerance.
  Model m = urdf::loadRobot(test::dmcJaxonSide());
  m.inertia[m.bodyId("RLEG_LINK2")].mass *= 1.01;
  const auto r = sim::checkDynamicsAgainstSimbody(m, test::dmcJaxonUrdf(), 5, 1);
  EXPECT_GT(r.massMatrix, 1e-5);
  EXPECT_GT(r.gravity, 1e-5);
  EXPECT_GT(r.inverseDynamics, 1e-5);
}

// A NaN must fail the check, not vanish: std::max(0, NaN) is 0, so a running max from 0 would report a
// model with one NaN inertia as agreeing exactly (and `dmc-model check-dynamics` would print PASS).
TEST(DynamicsVsSimbody, ANonFiniteModelFails) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  Model m = urdf::loadRobot(test::dmcJaxonSide());
  m.inertia[m.bodyId("RLEG_LINK2")].mass = kNaN;
  const auto r = sim::checkDynamicsAgainstSimbody(m, test::dmcJaxonUrdf(), 3, 1);
  EXPECT_FALSE(r.finite());
  EXPECT_TRUE(std::isnan(r.massMatrix));
  EXPECT_TRUE(std::isnan(r.inverseDynamics));
  EXPECT_FALSE(r.worst() <= kTol);  // the tool's PASS test
  // One NaN figure fails the whole result, and a NaN among finite samples survives the running worst.
  sim::DynamicsCheckResult one;
  one.gravity = kNaN;
  EXPECT_FALSE(one.worst() <= kTol);
  double worst = 0.0;
  for (double e : {1e-12, kNaN, 1e-13}) test::keepWorst(worst, e);
  EXPECT_TRUE(std::isnan(worst));
}

// The loader's tolerance and the plant's agree (issue 15): massless moving bodies, a massless or an
// inertialess moving leaf held fixed (a Weld at q = 0 in Simbody), clamped inertia rounding, dropped zero-mass inertias, mimic
// joints as independent joints — floating and fixed base.
TEST(DynamicsVsSimbody, LoaderQuirkFixtures) {
  for (const char* f : {"massless_frames.urdf", "inertia_without_mass.urdf", "massless_moving_body.urdf",
                        "zero_mass_moving_body.urdf", "massless_moving_leaf.urdf", "inertialess_moving_leaf.urdf",
                        "inertialess_leaf_massless_child.urdf", "inertialess_variants.urdf",
                        "inertia_rounding.urdf",
                        "mimic.urdf", "unnamed_robot.urdf", "no_limits.urdf"}) {
    SCOPED_TRACE(f);
    const std::string p = test::sourcePath(std::string("tests/data/quirks/") + f);
    expectAgrees(urdf::loadUrdf(p), p);
    expectAgrees(urdf::loadUrdf(p, {JointType::Fixed}), p);
  }
}

TEST(DynamicsVsSimbody, Talos) {
  DMC_REQUIRE_TALOS();
  expectAgrees(urdf::loadRobot(test::talosSide()), test::talosUrdf());
}
