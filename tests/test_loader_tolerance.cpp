// The loader's tolerance (issue 15, item 1): each quirk fixture of tests/data/quirks/ is accepted with its
// documented warning (and rejected under strict); real errors stay errors; package:// resolution; the
// side-file skeleton of dmc-model init (item 4).
#include "test_support.hpp"

#include <cstdlib>
#include <fstream>

using namespace dmc;

namespace {

std::string quirk(const std::string& f) { return test::sourcePath("tests/data/quirks/" + f); }

/// Loads `file`, returns the warning codes in order.
std::vector<std::string> codesOf(const std::string& file, Model* out = nullptr, urdf::LoadOptions o = {}) {
  urdf::LoadReport r;
  o.report = &r;
  Model m = urdf::loadRobot(file, o);
  if (out) *out = m;
  std::vector<std::string> codes;
  for (const auto& w : r.warnings) {
    codes.push_back(w.code);
    EXPECT_NE(w.message.find(urdf::resolveUrdfPath(file)), std::string::npos) << w.message;  // the URDF,
    EXPECT_NE(w.message.find(w.element), std::string::npos) << w.message;  // the element
  }
  return codes;
}

/// Under strict the same file is a DescriptionError that lists every warning code.
void expectStrictRejects(const std::string& file, const std::vector<std::string>& codes) {
  urdf::LoadOptions o;
  o.strict = true;
  try {
    urdf::loadRobot(file, o);
    FAIL() << file << ": strict load did not throw";
  } catch (const DescriptionError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find(file), std::string::npos) << w;
    EXPECT_NE(w.find("strict"), std::string::npos) << w;
    for (const auto& c : codes) EXPECT_NE(w.find("[" + c + "]"), std::string::npos) << c << " in " << w;
  }
}

using Codes = std::vector<std::string>;

}  // namespace

TEST(LoaderTolerance, MasslessFramesAreAcceptedSilently) {
  Model m;
  EXPECT_EQ(codesOf(quirk("massless_frames.urdf"), &m), Codes{});
  EXPECT_EQ(m.nbodies, 2);
  EXPECT_DOUBLE_EQ(m.totalMass(), 2.0);
  for (const char* f : {"imu_link", "camera_link", "tool_frame"}) EXPECT_TRUE(m.has(Model::NameKind::Frame, f)) << f;
  urdf::LoadOptions strict;
  strict.strict = true;
  EXPECT_NO_THROW(urdf::loadRobot(quirk("massless_frames.urdf"), strict));
}

TEST(LoaderTolerance, ZeroMassWithInertiaIsDroppedWithAWarning) {
  Model m;
  EXPECT_EQ(codesOf(quirk("inertia_without_mass.urdf"), &m), Codes{"inertia_without_mass"});
  EXPECT_DOUBLE_EQ(m.totalMass(), 2.0);
  EXPECT_TRUE(m.inertia[1].Ic.isApprox(Mat3::Identity() * 0.01));  // link1 alone: cover_link's inertia dropped
  expectStrictRejects(quirk("inertia_without_mass.urdf"), {"inertia_without_mass"});
}

TEST(LoaderTolerance, MasslessMovingBodyWithMassBelowIsKept) {
  Model m;
  EXPECT_EQ(codesOf(quirk("massless_moving_body.urdf"), &m), Codes{"massless_moving_body"});
  EXPECT_EQ(m.nv, 6 + 2);
  EXPECT_EQ(m.inertia[m.bodyId("link1")].mass, 0.0);
  EXPECT_EQ(codesOf(quirk("zero_mass_moving_body.urdf")), (Codes{"inertia_without_mass", "massless_moving_body"}));
  expectStrictRejects(quirk("massless_moving_body.urdf"), {"massless_moving_body"});
  // The mass matrix stays positive definite: the composite inertia of link1's subtree has link2's mass.
  Data d(m);
  crba(m, d, neutral(m));
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<MatX>(d.M).eigenvalues().minCoeff(), 0.0);
}

TEST(LoaderTolerance, MasslessMovingLeafIsHeldFixed) {
  Model m;
  EXPECT_EQ(codesOf(quirk("massless_moving_leaf.urdf"), &m), Codes{"massless_moving_leaf"});
  EXPECT_EQ(m.nv, 6 + 1);  // joint1 only: laser_joint is held at q = 0
  EXPECT_EQ(m.find(Model::NameKind::Joint, "laser_joint"), kInvalidIndex);
  EXPECT_EQ(m.frames[m.frameId("laser_link")].body, m.bodyId("link1"));
  EXPECT_TRUE(m.frames[m.frameId("laser_link")].placement.p.isApprox(Vec3(0, 0, 0.15)));
  expectStrictRejects(quirk("massless_moving_leaf.urdf"), {"massless_moving_leaf"});
}

// The same rule for a leaf with mass but no moment about its joint's axis (point masses on it): a zero
// diagonal of M otherwise. Given a moment (the same leaf off the axis), the joint moves.
TEST(LoaderTolerance, InertialessMovingLeafIsHeldFixed) {
  Model m;
  EXPECT_EQ(codesOf(quirk("inertialess_moving_leaf.urdf"), &m), Codes{"inertialess_moving_leaf"});
  EXPECT_EQ(m.nv, 6 + 1);
  EXPECT_EQ(m.find(Model::NameKind::Joint, "laser_joint"), kInvalidIndex);
  EXPECT_EQ(m.frames[m.frameId("lens_link")].body, m.bodyId("link1"));
  EXPECT_NEAR(m.totalMass(), 2.25, 1e-12);  // its mass stays, on link1
  Data d(m);
  crba(m, d, neutral(m));
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<MatX>(d.M).eigenvalues().minCoeff(), 0.0);
  expectStrictRejects(quirk("inertialess_moving_leaf.urdf"), {"inertialess_moving_leaf"});
  std::string offAxis = test::readAll(quirk("inertialess_moving_leaf.urdf"));
  const std::string lens = R"(<origin xyz="0 0 0.04" rpy="0 0 0"/>)";
  offAxis.replace(offAxis.find(lens), lens.size(), R"(<origin xyz="0.01 0 0.04" rpy="0 0 0"/>)");
  const Model moving = urdf::loadUrdfString(offAxis, "off_axis.urdf");
  EXPECT_EQ(moving.nv, 6 + 2);  // 0.05 kg at 1 cm: 5e-6 kg m^2 about the axis
  // A massless moving child is held fixed, so it does not make the leaf's subtree any less rigid.
  Model both;
  EXPECT_EQ(codesOf(quirk("inertialess_leaf_massless_child.urdf"), &both),
            (Codes{"inertialess_moving_leaf", "massless_moving_leaf"}));
  EXPECT_EQ(both.nv, 6 + 1);
  // A continuous joint on a rotated, unnormalized axis, a held pin below it, and a slider (whose point
  // mass is its inertia: it moves).
  Model variants;
  EXPECT_EQ(codesOf(quirk("inertialess_variants.urdf"), &variants),
            (Codes{"inertialess_moving_leaf", "inertialess_moving_leaf"}));
  EXPECT_EQ(variants.nv, 6 + 2);
  EXPECT_NE(variants.find(Model::NameKind::Joint, "slide_joint"), kInvalidIndex);
  EXPECT_EQ(variants.frames[variants.frameId("twist_link")].body, variants.bodyId("link1"));
}

TEST(LoaderTolerance, InertiaRoundingIsClampedWithinTheTolerance) {
  Model m;
  EXPECT_EQ(codesOf(quirk("inertia_rounding.urdf"), &m), (Codes{"inertia_fixed_up", "inertia_fixed_up"}));
  for (Index b = 1; b < m.nbodies; ++b) {
    const Vec3 e = Eigen::SelfAdjointEigenSolver<Mat3>(m.inertia[b].Ic).eigenvalues();
    EXPECT_GE(e(0), -1e-18) << m.bodyNames[b];
    EXPECT_GE(e(0) + e(1), e(2) - 1e-15) << m.bodyNames[b];
  }
  expectStrictRejects(quirk("inertia_rounding.urdf"), {"inertia_fixed_up"});
  // A tighter tolerance rejects the same file, naming the link and the rule.
  urdf::LoadOptions tight;
  tight.inertiaTolerance = 1e-9;
  try {
    urdf::loadRobot(quirk("inertia_rounding.urdf"), tight);
    FAIL() << "no throw";
  } catch (const DescriptionError& e) {
    EXPECT_NE(std::string(e.what()).find("link 'link1' <inertial>: inertia is not positive definite"), std::string::npos)
        << e.what();
  }
}

TEST(LoaderTolerance, AcceptedInertiasAreUntouched) {
  // No clamping, no change: the figures of robots that need no tolerance stay bit for bit.
  Mat3 I;
  I << 0.3, 0.01, -0.02, 0.01, 0.2, 0.005, -0.02, 0.005, 0.25;
  const InertiaAcceptance a = acceptRotationalInertia(I, 2.0, 1e-6);
  EXPECT_TRUE(a.error.empty());
  EXPECT_TRUE(a.fixed.empty());
  EXPECT_EQ(a.I, I);
}

TEST(LoaderTolerance, MimicJointsAreIndependentJoints) {
  Model m;
  EXPECT_EQ(codesOf(quirk("mimic.urdf"), &m), Codes{"mimic_independent"});
  EXPECT_EQ(m.nv, 6 + 3);
  EXPECT_NE(m.find(Model::NameKind::Joint, "finger_right_joint"), kInvalidIndex);
  urdf::LoadOptions follow;
  follow.mimic = MimicPolicy::Follow;
  try {
    urdf::loadRobot(quirk("mimic.urdf"), follow);
    FAIL() << "no throw";
  } catch (const DescriptionError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("joint 'finger_right_joint'"), std::string::npos) << w;
    EXPECT_NE(w.find("'follow' is not implemented"), std::string::npos) << w;
  }
}

TEST(LoaderTolerance, GazeboAndTransmissionElementsAreIgnored) {
  Model m;
  EXPECT_EQ(codesOf(quirk("gazebo_transmission.urdf"), &m), Codes{});
  EXPECT_EQ(m.nv, 7);
}

TEST(LoaderTolerance, AnUnnamedRobotIsNamedAfterItsFile) {
  Model m;
  EXPECT_EQ(codesOf(quirk("unnamed_robot.urdf"), &m), Codes{"unnamed_robot"});
  EXPECT_EQ(m.name, "unnamed_robot");
  bool renamed = true;
  EXPECT_EQ(urdf::parsableUrdfText("<robot name=\"a\"><link name=\"b\"/></robot>", "x", &renamed),
            "<robot name=\"a\"><link name=\"b\"/></robot>");
  EXPECT_FALSE(renamed);
}

TEST(LoaderTolerance, AJointWithoutLimitsIsWarnedAbout) {
  Model m;
  EXPECT_EQ(codesOf(quirk("no_limits.urdf"), &m), Codes{"joint_without_limits"});
  EXPECT_TRUE(std::isinf(m.effortLimit[m.idxV[1]]));
}

TEST(LoaderTolerance, PackagePathsResolveThroughTheSideFileOrRosPackagePath) {
  ::unsetenv("ROS_PACKAGE_PATH");
  urdf::LoadReport r;
  urdf::LoadOptions o;
  o.report = &r;
  EXPECT_EQ(codesOf(quirk("package_meshes.urdf")), Codes{"unresolved_mesh"});  // the kinematics still loads
  urdf::loadRobot(quirk("package_meshes.yaml"), o);
  EXPECT_TRUE(r.warnings.empty());
  ASSERT_EQ(r.meshes.size(), 4u);
  for (const auto& f : r.meshes) EXPECT_EQ(f.path, quirk("pkg/meshes/box.stl")) << f.uri;
  // ROS_PACKAGE_PATH: folder/NAME/rest, so a folder whose quirk_description/ is the package.
  const std::string root = test::scratchDir("ros_package_path");
  std::filesystem::create_directories(root + "/quirk_description/meshes");
  std::filesystem::copy_file(quirk("pkg/meshes/box.stl"), root + "/quirk_description/meshes/box.stl");
  ::setenv("ROS_PACKAGE_PATH", ("/nonexistent:" + root).c_str(), 1);
  EXPECT_EQ(codesOf(quirk("package_meshes.urdf")), Codes{});
  ::unsetenv("ROS_PACKAGE_PATH");
  // Needed now: the error names the URI.
  try {
    urdf::requireResource("package://nowhere/x.stl", ".", {});
    FAIL() << "no throw";
  } catch (const DescriptionError& e) {
    EXPECT_NE(std::string(e.what()).find("package://nowhere/x.stl"), std::string::npos);
  }
}

TEST(LoaderTolerance, RealErrorsStayErrors) {
  const std::string b = test::sourcePath("tests/data/broken/");
  for (const auto& [f, what] : std::vector<std::pair<std::string, std::string>>{
           {"negative_mass.urdf", "link 'link1' <inertial>: mass -1"},
           {"nan_mass.urdf", "not a valid URDF"},
           {"loop.urdf", "loop"},
           {"unknown_parent_link.urdf", "ghost"},
           {"mimic_unknown_joint.urdf", "joint 'joint2': <mimic> names unknown joint 'ghost'"}}) {
    try {
      urdf::loadRobot(b + f);
      ADD_FAILURE() << f << ": no throw";
    } catch (const DescriptionError& e) {
      const std::string w = e.what();
      EXPECT_NE(w.find(b + f), std::string::npos) << w;
      EXPECT_NE(w.find(what), std::string::npos) << w;
    }
  }
}

TEST(SideFileSkeleton, TheUnfilledSkeletonIsRefusedAndAFilledOneLoads) {
  const std::string dir = test::scratchDir("skeleton");
  std::filesystem::copy_file(test::sourcePath("tests/data/tiny_arm.urdf"), dir + "/tiny_arm.urdf");
  const std::string text = urdf::sideFileSkeleton(dir + "/tiny_arm.urdf", "tiny_arm.urdf");
  for (const char* j : {"joint1:", "joint2:", "joint3:"}) EXPECT_NE(text.find(j), std::string::npos) << text;
  std::ofstream(dir + "/robot.yaml") << text;
  try {
    urdf::loadRobot(dir + "/robot.yaml");
    FAIL() << "the skeleton loads unfilled";
  } catch (const DescriptionError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("robot.yaml: motors.motor_a.torque_constant: fill in this value"), std::string::npos) << w;
  }
  std::string filled = text;
  for (const auto& [k, v] : std::vector<std::pair<std::string, std::string>>{
           {"torque_constant: FILL_IN", "torque_constant: 0.03"}, {"rotor_inertia: FILL_IN", "rotor_inertia: 2e-6"},
           {"resistance: FILL_IN", "resistance: 0.8"}, {"inductance: FILL_IN", "inductance: 1e-4"},
           {"bus_voltage: FILL_IN", "bus_voltage: 48"}, {"motor: FILL_IN", "motor: motor_a"},
           {"gear_ratio: FILL_IN", "gear_ratio: 100"}})
    for (std::size_t p = filled.find(k); p != std::string::npos; p = filled.find(k)) filled.replace(p, k.size(), v);
  std::ofstream(dir + "/filled.yaml") << filled;
  const Model m = urdf::loadRobot(dir + "/filled.yaml");
  EXPECT_EQ(m.numActuated(), 3);
  EXPECT_TRUE(m.motors[1].present);
}

TEST(LoaderTolerance, TheSideFileChoosesTheMimicPolicy) {
  const std::string dir = test::scratchDir("mimic_side");
  std::filesystem::copy_file(quirk("mimic.urdf"), dir + "/mimic.urdf");
  const std::string side = "format: 1\nurdf: mimic.urdf\nmotors:\n"
                           "  m: {torque_constant: 0.03, rotor_inertia: 2.0e-6, resistance: 0.8, inductance: 1.0e-4, bus_voltage: 48.0}\n"
                           "joints:\n  joint1: {motor: m, gear_ratio: 100}\n  finger_left_joint: {motor: m, gear_ratio: 100}\n"
                           "  finger_right_joint: {motor: m, gear_ratio: 100}\n";
  std::ofstream(dir + "/independent.yaml") << side << "mimic: independent\n";
  EXPECT_EQ(codesOf(dir + "/independent.yaml"), Codes{"mimic_independent"});
  std::ofstream(dir + "/follow.yaml") << side << "mimic: follow\n";
  std::ofstream(dir + "/bad.yaml") << side << "mimic: sideways\n";
  for (const auto& [f, what] : std::vector<std::pair<std::string, std::string>>{
           {"follow.yaml", "joint 'finger_right_joint': mimics 'finger_left_joint': the mimic policy 'follow' is not implemented"},
           {"bad.yaml", "bad.yaml: mimic: must be 'independent' or 'follow'"}}) {
    try {
      urdf::loadRobot(dir + "/" + f);
      ADD_FAILURE() << f << ": no throw";
    } catch (const DescriptionError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  }
}
