// dmc's mass matrix, gravity and inverse dynamics (with external wrenches) against Simbody, an independent
// implementation built directly from the same URDF (sim/urdf_simbody.cpp: one Simbody body per link, Welds
// for fixed joints, so not even the fixed-joint merging is shared).
#include "test_support.hpp"

#include "dynamics_check.hpp"

using namespace dmc;

namespace {
constexpr double kTol = 1e-9;
constexpr int kSamples = 100;

void expectAgrees(const Model& m, const std::string& urdf) {
  const auto r = sim::checkDynamicsAgainstSimbody(m, urdf, kSamples, 42);
  EXPECT_EQ(r.samples, kSamples);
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
