// The robot descriptions: the project's JAXON-class model, the shared JAXON, side-file validation and the
// rejection of broken URDFs.
#include "test_support.hpp"
#include "tiny_arm_files.hpp"

#include <fstream>
#include <limits>

using namespace dmc;

TEST(DmcJaxon, IsAJaxonClassHumanoid) {
  const Model m = urdf::loadRobot(test::dmcJaxonSide());
  EXPECT_EQ(m.numActuated(), 33);
  EXPECT_EQ(m.nv, 39);
  EXPECT_EQ(m.nq, 40);
  EXPECT_TRUE(m.hasFreeFlyer());
  EXPECT_GE(m.totalMass(), 110.0);
  EXPECT_LE(m.totalMass(), 130.0);
  for (Index b = 0; b < m.nbodies; ++b) {
    EXPECT_GT(m.inertia[b].mass, 0.1) << m.bodyNames[b];
    EXPECT_TRUE(checkRotationalInertia(m.inertia[b].Ic).empty()) << m.bodyNames[b];
  }
  Data d(m);
  forwardKinematics(m, d, neutral(m));
  updateFramePlacements(m, d);
  const double sole = d.oMf[m.frameId("rleg_sole")].p.z();
  const double head = d.oMf[m.frameId("HEAD_LINK1")].p.z();
  EXPECT_GT(head - sole, 1.55);  // head link origin; the head top is above it
  EXPECT_LT(head - sole, 1.9);
  // Fixed links are merged, with their mass, into the wrist body.
  EXPECT_EQ(m.frames[m.frameId("RARM_HAND")].body, m.bodyId("RARM_LINK7"));
}

TEST(DmcJaxon, CarriesTheMotorDataAndLimitsOfTheRealRobot) {
  const Model m = urdf::loadRobot(test::dmcJaxonSide());
  const std::map<std::string, std::pair<double, double>> gearEffort = {
      {"RLEG_JOINT0", {240, 246}}, {"RLEG_JOINT1", {384, 394}}, {"RLEG_JOINT2", {240, 492}},
      {"RLEG_JOINT3", {240, 492}}, {"RLEG_JOINT4", {288, 295}}, {"RLEG_JOINT5", {241.5, 248}},
      {"CHEST_JOINT0", {384, 787}}, {"CHEST_JOINT1", {384, 787}}, {"CHEST_JOINT2", {384, 394}},
      {"RARM_JOINT4", {460.8, 472}}, {"RARM_JOINT7", {463.68, 472}}, {"HEAD_JOINT0", {460.8, 472}}};
  for (const auto& [j, ge] : gearEffort) {
    const Index b = m.jointId(j);
    EXPECT_DOUBLE_EQ(m.motors[b].gear_ratio, ge.first) << j;
    EXPECT_NEAR(m.effortLimit[m.idxV[b]], ge.second, 1.0) << j;
  }
  for (Index b = 1; b < m.nbodies; ++b) {
    const auto& mo = m.motors[b];
    ASSERT_TRUE(mo.present) << m.jointNames[b];
    EXPECT_DOUBLE_EQ(mo.torque_constant, 0.0205);
    EXPECT_DOUBLE_EQ(mo.rotor_inertia, 7e-6);
    EXPECT_GT(mo.resistance, 0.0);
    EXPECT_GT(mo.inductance, 0.0);
    const bool leg = m.jointNames[b].find("LEG") != std::string::npos;
    EXPECT_DOUBLE_EQ(m.velocityLimit[m.idxV[b]], leg ? 17.0 : 4.0) << m.jointNames[b];
    EXPECT_LT(m.lowerPositionLimit[m.idxQ[b]], m.upperPositionLimit[m.idxQ[b]]);
  }
}

TEST(DmcJaxon, DeclaresSensorsAndContacts) {
  const Model m = urdf::loadRobot(test::dmcJaxonSide());
  ASSERT_EQ(m.forceSensors.size(), 4u);
  ASSERT_EQ(m.imus.size(), 1u);
  EXPECT_EQ(m.frames[m.imus[0].frame].body, 0);
  const std::map<std::string, std::pair<std::string, bool>> contacts = {
      {"rleg_sole", {"RLEG_LINK5", true}}, {"lleg_sole", {"LLEG_LINK5", true}},
      {"rarm_palm", {"RARM_LINK7", true}}, {"larm_palm", {"LARM_LINK7", true}},
      {"rleg_thigh_back", {"RLEG_LINK2", false}}, {"lleg_thigh_back", {"LLEG_LINK2", false}}};
  for (const auto& [n, bs] : contacts) {
    const auto& c = m.contacts[m.contactId(n)];
    EXPECT_EQ(m.bodyNames[m.frames[c.frame].body], bs.first) << n;
    EXPECT_EQ(c.sensed(), bs.second) << n;
    EXPECT_GT(c.size_x, 0.0);
    EXPECT_GT(c.size_y, 0.0);
  }
  // Sitting: thighs horizontal (hip pitch -pi/2), knees bent; the thigh-back normal must point up.
  VecX q = neutral(m);
  q[m.idxQ[m.jointId("RLEG_JOINT2")]] = -M_PI / 2;
  q[m.idxQ[m.jointId("RLEG_JOINT3")]] = M_PI / 2;
  Data d(m);
  forwardKinematics(m, d, q);
  updateFramePlacements(m, d);
  EXPECT_GT(d.oMf[m.frameId("rleg_thigh_back")].R.col(2).z(), 0.99);
  EXPECT_GT(m.contactSpheres.size(), 10u);
}

TEST(SharedJaxon, LoadsWithItsSideFile) {
  DMC_REQUIRE_JAXON();
  const Model m = urdf::loadRobot(test::jaxonSide());
  EXPECT_EQ(m.nv, 44);
  EXPECT_NEAR(m.totalMass(), 131.7, 0.5);
  EXPECT_EQ(m.contacts.size(), 7u);  // soles, palms, thighs and the buttocks (pelvis_seat)
  // Thighs horizontal: the buttocks' spheres and the pelvis_seat contact lie on the thighs' back plane, so
  // the seat is one flat surface (until session 18 the buttocks floated 1.5 cm above it).
  VecX q = neutral(m);
  for (const char* j : {"RLEG_JOINT2", "LLEG_JOINT2"}) q[m.idxQ[m.jointId(j)]] = -M_PI / 2;
  Data d(m);
  forwardKinematics(m, d, q);
  updateFramePlacements(m, d);
  const double seat = d.oMf[m.frameId("rleg_thigh_back")].p.z();
  EXPECT_NEAR(d.oMf[m.frameId("pelvis_seat")].p.z(), seat, 1e-3);
  int buttocks = 0;
  for (const auto& sp : m.contactSpheres)
    if (sp.body == 0) {
      EXPECT_NEAR(d.oMi[0].act(sp.center).z() - sp.radius, seat, 1e-3);
      ++buttocks;
    }
  EXPECT_EQ(buttocks, 2);
  const Model bare = urdf::loadUrdf(test::jaxonUrdf());
  EXPECT_EQ(bare.nv, 44);
  EXPECT_FALSE(bare.motors[1].present);
}

namespace {
std::string writeTemp(const std::string& name, const std::string& text) {
  static const std::string dir = test::scratchDir("side_files");
  return test::writeBesideTinyArm(dir, name, text);
}

std::string sideFile() {
  std::ifstream in(test::sourcePath("tests/data/tiny_arm.yaml"));
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const auto p = s.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  return s.replace(p, from.size(), to);
}

void expectError(const std::string& path, const std::vector<std::string>& parts) {
  try {
    urdf::loadRobot(path);
    ADD_FAILURE() << path << " loaded";
  } catch (const ModelError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(std::filesystem::path(path).filename().string()), std::string::npos) << msg;
    for (const auto& p : parts) EXPECT_NE(msg.find(p), std::string::npos) << "'" << p << "' not in: " << msg;
  }
}
}  // namespace

TEST(SideFile, TheValidOneLoads) {
  const Model m = urdf::loadRobot(writeTemp("ok.yaml", sideFile()));
  EXPECT_EQ(m.numActuated(), 3);
  EXPECT_EQ(m.contacts.size(), 1u);
  EXPECT_TRUE(m.contacts[0].sensed());
  EXPECT_DOUBLE_EQ(m.motors[m.jointId("joint2")].gear_ratio, 120.0);
}

// A contact's max_normal_force: unlimited when absent, the side file's value in N when given.
TEST(SideFile, AContactsMaxNormalForceIsUnlimitedUnlessGiven) {
  const std::string s = sideFile();
  EXPECT_EQ(urdf::loadRobot(writeTemp("ok.yaml", s)).contacts[0].maxNormalForce, std::numeric_limits<double>::infinity());
  const Model m = urdf::loadRobot(
      writeTemp("capped.yaml", replaced(s, "size: [0.05, 0.05]", "size: [0.05, 0.05], max_normal_force: 80")));
  EXPECT_DOUBLE_EQ(m.contacts[0].maxNormalForce, 80.0);
  EXPECT_DOUBLE_EQ(m.contacts[0].limitFz(5000.0), 80.0);
  EXPECT_DOUBLE_EQ(m.contacts[0].limitFz(20.0), 20.0);
}

TEST(SideFile, EveryMistakeNamesFileAndKey) {
  const std::string s = sideFile();
  expectError(writeTemp("unknown_top.yaml", s + "colour: red\n"), {"colour", "unknown key"});
  expectError(writeTemp("unknown_motor_key.yaml", replaced(s, "bus_voltage: 48.0", "bus_voltage: 48.0\n    kv: 3")),
              {"motors.small_motor.kv", "unknown key"});
  expectError(writeTemp("negative_r.yaml", replaced(s, "resistance: 0.8", "resistance: -0.8")),
              {"motors.small_motor.resistance", "> 0"});
  expectError(writeTemp("not_number.yaml", replaced(s, "gear_ratio: 120", "gear_ratio: lots")),
              {"joints.joint2.gear_ratio", "not a number"});
  expectError(writeTemp("missing_gear.yaml", replaced(s, "{motor: small_motor, gear_ratio: 80}", "{motor: small_motor}")),
              {"joints.joint3.gear_ratio", "missing"});
  expectError(writeTemp("missing_joint.yaml", replaced(s, "  joint3: {motor: small_motor, gear_ratio: 80}\n", "")),
              {"joints", "joint3"});
  expectError(writeTemp("unknown_joint.yaml", replaced(s, "joint3:", "joint9:")), {"joints.joint9"});
  expectError(writeTemp("unknown_motor.yaml", replaced(s, "{motor: small_motor, gear_ratio: 80}", "{motor: big, gear_ratio: 80}")),
              {"joints.joint3.motor", "big"});
  expectError(writeTemp("unknown_link.yaml", replaced(s, "{link: link3, xyz: [0, 0, 0.24]", "{link: link7, xyz: [0, 0, 0.24]")),
              {"force_sensors.wrist_fs.link", "link7"});
  expectError(writeTemp("unknown_sensor.yaml", replaced(s, "sensor: wrist_fs", "sensor: ankle_fs")),
              {"contacts.tool_tip.sensor", "ankle_fs"});
  expectError(writeTemp("bad_xyz.yaml", replaced(s, "xyz: [0, 0, 0.02]", "xyz: [0, 0]")), {"imus.base_imu.xyz", "3 numbers"});
  expectError(writeTemp("bad_size.yaml", replaced(s, "size: [0.05, 0.05]", "size: [0.05, -1]")), {"contacts.tool_tip.size"});
  expectError(writeTemp("bad_max_fz.yaml", replaced(s, "size: [0.05, 0.05]", "size: [0.05, 0.05], max_normal_force: 0")),
              {"contacts.tool_tip.max_normal_force", "> 0"});
  expectError(writeTemp("nan_max_fz.yaml", replaced(s, "size: [0.05, 0.05]", "size: [0.05, 0.05], max_normal_force: .nan")),
              {"contacts.tool_tip.max_normal_force"});
  expectError(writeTemp("format.yaml", replaced(s, "format: 1", "format: 2")), {"format", "unsupported"});
  expectError(writeTemp("syntax.yaml", s + "joints: [unclosed\n"), {"YAML"});
  expectError(writeTemp("no_urdf.yaml", replaced(s, "urdf: tiny_arm.urdf", "urdf: nowhere.urdf")), {"nowhere.urdf", "does not exist"});
  expectError(writeTemp("empty.yaml", ""), {"empty"});
}

namespace {
const char* kPosture =
    "postures:\n"
    "  sitting:\n"
    "    joints: {joint2: 0.5, joint3: -0.25}\n"
    "    seat: [link3]\n"
    "    overhang_link: link2\n"
    "    hands: {links: [link3], joints: {joint1: 2, joint3: [-1, 0.1]}, range: [0, 1.2]}\n";
}  // namespace

// Named postures: the side file, not the code, says which joints a posture sets and which links sit.
TEST(SideFile, NamedPosturesCarryJointsSeatAndReach) {
  const Model m = urdf::loadRobot(writeTemp("posture.yaml", sideFile() + kPosture));
  ASSERT_EQ(m.postures.size(), 1u);
  const NamedPosture& p = m.postures[m.id(Model::NameKind::Posture, "sitting")];
  ASSERT_EQ(p.joints.size(), 2u);
  EXPECT_EQ(p.joints[0].body, m.jointId("joint2"));
  EXPECT_DOUBLE_EQ(p.joints[0].value, 0.5);
  EXPECT_EQ(p.joints[1].body, m.jointId("joint3"));
  EXPECT_DOUBLE_EQ(p.joints[1].value, -0.25);
  EXPECT_EQ(p.seatBodies, std::vector<Index>{m.bodyId("link3")});
  EXPECT_EQ(p.overhangFrame, m.frameId("link2"));
  EXPECT_DOUBLE_EQ(p.overhang, 0.03);  // the default: the knee 3 cm beyond the edge
  const Model far = urdf::loadRobot(writeTemp("posture_far.yaml", replaced(sideFile() + kPosture, "overhang_link: link2",
                                                                           "overhang_link: link2\n    overhang: 0.15")));
  EXPECT_DOUBLE_EQ(far.postures[0].overhang, 0.15);
  EXPECT_EQ(p.reach.bodies, std::vector<Index>{m.bodyId("link3")});
  ASSERT_EQ(p.reach.joints.size(), 2u);
  EXPECT_EQ(p.reach.joints[0].body, m.jointId("joint1"));
  EXPECT_DOUBLE_EQ(p.reach.joints[0].value, 2.0);
  EXPECT_DOUBLE_EQ(p.reach.joints[0].offset, 0.0);
  EXPECT_DOUBLE_EQ(p.reach.joints[1].value, -1.0);  // [coefficient, offset]
  EXPECT_DOUBLE_EQ(p.reach.joints[1].offset, 0.1);
  EXPECT_DOUBLE_EQ(p.reach.hi, 1.2);
  EXPECT_FALSE(m.has(Model::NameKind::Posture, "standing"));
}

TEST(SideFile, PostureMistakesNameFileAndKey) {
  const std::string s = sideFile() + kPosture;
  expectError(writeTemp("posture_joint.yaml", replaced(s, "joint3: -0.25", "knee: -0.25")),
              {"postures.sitting.joints.knee", "joint"});
  expectError(writeTemp("posture_link.yaml", replaced(s, "seat: [link3]", "seat: [thigh]")),
              {"postures.sitting.seat[0]", "thigh"});
  expectError(writeTemp("posture_range.yaml", replaced(s, "range: [0, 1.2]", "range: [1.2, 0]")),
              {"postures.sitting.hands.range", "lo must be < hi"});
  expectError(writeTemp("posture_pair.yaml", replaced(s, "[-1, 0.1]", "[-1, 0.1, 3]")),
              {"postures.sitting.hands.joints.joint3", "[coefficient, offset]"});
  expectError(writeTemp("posture_key.yaml", replaced(s, "overhang_link:", "overhang_frame:")),
              {"postures.sitting.overhang_frame", "unknown key"});
  const std::string overhang = "overhang_link: link2\n    overhang: ";
  for (const char* far : {"2.0", "-1.5"})
    expectError(writeTemp("posture_overhang.yaml", replaced(s, "overhang_link: link2", overhang + far)),
                {"postures.sitting.overhang", "within [-1, 1]"});
  expectError(writeTemp("posture_overhang_nan.yaml", replaced(s, "overhang_link: link2", overhang + ".nan")),
              {"postures.sitting.overhang", "finite"});
  expectError(writeTemp("posture_overhang_alone.yaml", replaced(s, "overhang_link: link2", "overhang: 0.1")),
              {"postures.sitting.overhang", "needs overhang_link"});
}

TEST(BrokenUrdf, EveryDefectIsRejectedWithAClearMessage) {
  const std::map<std::string, std::vector<std::string>> expected = {
      {"bad_limit.urdf", {"joint2", "lower limit"}},
      {"empty.urdf", {"empty"}},
      {"loop.urdf", {"link2", "loop"}},
      {"mimic_unknown_joint.urdf", {"joint2", "<mimic>", "ghost"}},
      {"nan_mass.urdf", {"link1", "mass"}},
      {"negative_mass.urdf", {"link1", "mass"}},
      {"no_links.urdf", {"link"}},
      {"not_positive_definite_inertia.urdf", {"link1", "positive definite"}},
      {"not_xml.urdf", {"not a valid URDF"}},
      {"triangle_inequality_inertia.urdf", {"link1", "triangle inequality"}},
      {"truncated.urdf", {"not a valid URDF"}},
      {"unknown_child_link.urdf", {"ghost"}},
      {"unknown_parent_link.urdf", {"ghost"}},
      {"unsupported_joint_floating.urdf", {"joint2", "floating"}},
      {"unsupported_joint_planar.urdf", {"joint2", "planar"}},
      {"zero_axis.urdf", {"joint2", "axis"}},
  };
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(test::sourcePath("tests/data/broken"))) {
    if (e.path().extension() != ".urdf") continue;
    ++files;
    const auto it = expected.find(e.path().filename().string());
    ASSERT_NE(it, expected.end()) << "no expectation for " << e.path();
    expectError(e.path().string(), it->second);
  }
  EXPECT_EQ(files, static_cast<int>(expected.size()));
}

TEST(BrokenUrdf, MissingFileAndDirectory) {
  expectError(test::sourcePath("tests/data/does_not_exist.urdf"), {"does not exist"});
  EXPECT_THROW(urdf::loadRobot(test::sourcePath("tests/data")), ModelError);
}

// Model::actuated: the one-dof joints in body order, their velocity indices contiguous after the root.
TEST(DmcJaxon, ListsTheActuatedJointsInBodyOrder) {
  const Model& m = test::dmcJaxon();
  ASSERT_EQ(static_cast<int>(m.actuated.size()), m.numActuated());
  for (std::size_t j = 0; j < m.actuated.size(); ++j) {
    const Index b = m.actuated[j];
    EXPECT_TRUE(m.isActuated(b));
    EXPECT_EQ(m.idxV[b], m.actuatedOffset() + static_cast<int>(j)) << m.jointNames[b];
    if (j > 0) {
      EXPECT_GT(b, m.actuated[j - 1]);
    }
  }
  EXPECT_FALSE(m.isActuated(0));  // the free flyer
}

// Model::find / has: one lookup per kind of name, kInvalidIndex when absent; id() throws naming kind and name.
TEST(DmcJaxon, FindsEveryKindOfName) {
  const Model& m = test::dmcJaxon();
  using K = Model::NameKind;
  EXPECT_EQ(m.find(K::Body, "RARM_LINK7"), m.bodyId("RARM_LINK7"));
  EXPECT_EQ(m.find(K::Joint, "RLEG_JOINT3"), m.jointId("RLEG_JOINT3"));
  EXPECT_EQ(m.find(K::Frame, "rleg_sole"), m.frameId("rleg_sole"));
  EXPECT_EQ(m.contacts[m.find(K::Contact, "lleg_thigh_back")].name, "lleg_thigh_back");
  ASSERT_FALSE(m.forceSensors.empty());
  EXPECT_EQ(m.find(K::ForceSensor, m.forceSensors.back().name), static_cast<Index>(m.forceSensors.size()) - 1);
  ASSERT_FALSE(m.imus.empty());
  EXPECT_EQ(m.find(K::Imu, m.imus[0].name), 0);
  EXPECT_TRUE(m.has(K::Frame, "RARM_HAND"));
  for (K k : {K::Body, K::Joint, K::Frame, K::Contact, K::ForceSensor, K::Imu}) {
    EXPECT_EQ(m.find(k, "no_such_name"), kInvalidIndex);
    EXPECT_FALSE(m.has(k, "no_such_name"));
  }
  try {
    m.id(K::ForceSensor, "no_such_name");
    FAIL() << "no throw";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("force sensor 'no_such_name'"), std::string::npos) << e.what();
  }
}

// The shared third-party robots load without error, each with exactly the warnings pinned here (by code,
// what the loader reports today); under strict the load fails listing every warning (what `dmc-model check
// --strict` prints), and loads when there is none.
namespace {
void expectStrictListsEveryWarning(const std::string& side, std::multiset<std::string> expectedCodes) {
  urdf::LoadReport r;
  urdf::LoadOptions o;
  o.report = &r;
  urdf::loadRobot(side, o);
  std::multiset<std::string> codes;
  for (const auto& x : r.warnings) codes.insert(x.code);
  EXPECT_EQ(codes, expectedCodes) << side;
  o.strict = true;
  if (r.warnings.empty()) {
    EXPECT_NO_THROW(urdf::loadRobot(side, o));
    return;
  }
  try {
    urdf::loadRobot(side, o);
    FAIL() << side << ": strict load did not throw";
  } catch (const DescriptionError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("strict: " + std::to_string(r.warnings.size()) + " warning(s)"), std::string::npos) << w;
    for (const auto& x : r.warnings) EXPECT_NE(w.find(x.message), std::string::npos) << x.message;
  }
}
}  // namespace

// JAXON's 78 meshes are package:// paths that nothing in the workplace resolves: one unresolved_mesh.
TEST(SharedJaxon, StrictListsWhatItWouldReject) {
  DMC_REQUIRE_JAXON();
  expectStrictListsEveryWarning(test::jaxonSide(), {"unresolved_mesh"});
}

TEST(Talos, LoadsWithItsSideFile) {
  DMC_REQUIRE_TALOS();
  urdf::LoadReport r;
  urdf::LoadOptions o;
  o.report = &r;
  const Model m = urdf::loadRobot(test::talosSide(), o);
  EXPECT_EQ(m.numActuated(), 32);
  EXPECT_EQ(m.nv, 38);
  EXPECT_NEAR(m.totalMass(), 90.3, 0.5);
  for (Index b = 1; b < m.nbodies; ++b) EXPECT_TRUE(m.motors[b].present) << m.jointNames[b];
  for (const char* c : {"rleg_sole", "lleg_sole", "rarm_palm", "larm_palm", "rleg_thigh_back", "lleg_thigh_back"})
    EXPECT_TRUE(m.has(Model::NameKind::Contact, c)) << c;
  EXPECT_EQ(m.forceSensors.size(), 4u);
  EXPECT_EQ(m.imus.size(), 1u);
  // Every mesh resolves through the side file's packages: map.
  ASSERT_FALSE(r.meshes.empty());
  for (const auto& f : r.meshes) EXPECT_FALSE(f.path.empty()) << f.uri;
  // None: its side file resolves every mesh, and its mimic joints are fixed joints in the reduced URDF (a
  // mimic_independent warning is for a moving mimic joint).
  expectStrictListsEveryWarning(test::talosSide(), {});
}

TEST(Talos, InitProposesASkeletonThatIsRefusedUntilFilled) {
  DMC_REQUIRE_TALOS();
  const std::string dir = test::scratchDir("talos_init");
  const std::string text = urdf::sideFileSkeleton(test::talosUrdf(), test::talosUrdf());
  for (const char* s : {"leg_left_1_joint: {motor: FILL_IN, gear_ratio: FILL_IN}", "gripper_right_joint: {motor: FILL_IN",
                        "wrist_left_ft: {link: wrist_left_ft_link", "wrist_right_ft: {link: wrist_right_ft_link",
                        "imu_sensor: {link: imu_link", "lleg_sole: {link: left_sole_link", "rleg_sole: {link: right_sole_link",
                        "larm_palm: {link: wrist_left_ft_tool_link", "lleg_thigh_back: {link: leg_left_3_link",
                        "root_link: base_link"})
    EXPECT_NE(text.find(s), std::string::npos) << s << " not in:\n" << text;
  std::ofstream(dir + "/robot.yaml") << text;
  try {
    urdf::loadRobot(dir + "/robot.yaml");
    FAIL() << "the unfilled skeleton loads";
  } catch (const DescriptionError& e) {
    EXPECT_NE(std::string(e.what()).find("fill in this value"), std::string::npos) << e.what();
  }
}
