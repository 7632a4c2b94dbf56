// Bad input gets a clear error or a defined safe fallback, never a crash, a silent wrap or lost data: one
// test per defect of the session-26 review, each failing without its fix.
#include "test_support.hpp"
#include "tiny_arm_files.hpp"

#include <dmc/contact_wrench_estimator.hpp>
#include <dmc/inverse_kinematics.hpp>
#include <dmc/support_polygon.hpp>

#include "sitting_fixture.hpp"

#include <fstream>
#include <limits>
#include <sstream>

using namespace dmc;

namespace {

/// `text` as `name` in a scratch folder that also holds tiny_arm.urdf (the side files' URDF).
std::string writeBeside(const std::string& name, const std::string& text) {
  static const std::string dir = test::scratchDir("bad_input");
  return test::writeBesideTinyArm(dir, name, text);
}

std::string tinyArmSide() { return test::readAll(test::sourcePath("tests/data/tiny_arm.yaml")); }
std::string tinyArmUrdf() { return test::readAll(test::sourcePath("tests/data/tiny_arm.urdf")); }

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const auto p = s.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  return p == std::string::npos ? s : s.replace(p, from.size(), to);
}

/// `f` throws std::invalid_argument whose message holds `what`.
template <class F>
void expectArgument(F&& f, const std::string& what) {
  try {
    f();
    ADD_FAILURE() << what << ": accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
}

/// The message of the DescriptionError that loading `path` throws ("" and a failure when it loads).
std::string loadError(const std::string& path) {
  try {
    urdf::loadRobot(path);
    ADD_FAILURE() << path << " loaded";
  } catch (const DescriptionError& e) {
    return e.what();
  }
  return "";
}

void expectAll(const std::string& msg, const std::vector<std::string>& parts) {
  for (const auto& p : parts) EXPECT_NE(msg.find(p), std::string::npos) << "'" << p << "' not in: " << msg;
}

/// The line (1-based) of the first occurrence of `what` in `text`.
int lineOf(const std::string& text, const std::string& what) {
  const auto p = text.find(what);
  EXPECT_NE(p, std::string::npos) << what;
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(p), '\n'));
}

}  // namespace

// 1. The root attitude is estimated from the IMU as if it sat on the root: an IMU on a chest link would
// tilt it with the chest joint. The online system refuses it, naming the IMU and the link.
TEST(BadInput, OnlineSystemRefusesAnImuOffTheRootNamingItAndItsLink) {
  Model m = test::dmcJaxon();
  EXPECT_NO_THROW(OnlineSystem(m, OnlineSystemConfig{}));
  const Index chest = m.frames[m.frameId("CHEST_LINK2")].body;
  ASSERT_GT(chest, 0);
  m.frames[m.imus[0].frame].body = chest;
  try {
    OnlineSystem sys(m, OnlineSystemConfig{});
    ADD_FAILURE() << "an IMU on " << m.bodyNames[chest] << " was accepted";
  } catch (const DescriptionError& e) {
    expectAll(e.what(), {m.imus[0].name, m.bodyNames[chest], "root"});
  }
}

// 1b. The support region has room for every contact's rectangle at once: a model with more contacts than
// that is refused at construction (its extra rectangles would otherwise be dropped from the support region
// without a word), one with exactly that many runs.
TEST(BadInput, OnlineSystemRefusesMoreContactsThanItsSupportRegionHolds) {
  Model m = test::dmcJaxon();
  const ContactSurface extra = m.contacts.back();
  while (m.contacts.size() < static_cast<std::size_t>(OnlineSystem::kMaxContacts)) m.contacts.push_back(extra);
  EXPECT_NO_THROW(OnlineSystem(m, OnlineSystemConfig{}));
  m.contacts.push_back(extra);
  try {
    OnlineSystem sys(m, OnlineSystemConfig{});
    ADD_FAILURE() << m.contacts.size() << " contacts were accepted";
  } catch (const DescriptionError& e) {
    expectAll(e.what(), {std::to_string(m.contacts.size()) + " contacts", "kMaxContacts"});
  }
}

// 1. dmc-model init proposes an IMU only on the root link: one named on another link is written as a
// comment and reported, and the root link gets the proposal instead.
TEST(BadInput, InitDoesNotProposeAnImuOffTheRoot) {
  const std::string urdf = writeBeside("imu_arm.urdf", replaced(tinyArmUrdf(), "</robot>", R"(  <link name="imu_link"/>
  <joint name="imu_joint" type="fixed">
    <parent link="link2"/>
    <child link="imu_link"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
  </joint>
</robot>)"));
  std::vector<std::string> warnings;
  const std::string text = urdf::sideFileSkeleton(urdf, "imu_arm.urdf", &warnings);
  ASSERT_EQ(warnings.size(), 1u);
  expectAll(warnings[0], {"imu_link", "root"});
  EXPECT_EQ(text.find("\n  imu: {link: imu_link"), std::string::npos) << text;
  EXPECT_NE(text.find("\n  # imu: {link: imu_link"), std::string::npos) << text;
  EXPECT_NE(text.find("\n  imu: {link: base"), std::string::npos) << text;
}

// 2. InvalidInput writes a defined wrench for every contact: the valid ones' references clipped to their
// limits (6000 N down to the 5000 N f_max), the invalid one zero; never what `out` held before.
TEST(BadInput, DistributionRefusalStillWritesEveryContactsWrench) {
  std::vector<DistributionContact> dc(2);
  dc[0].placement.p = Vec3(0.1, 0, 0);
  dc[1].placement.p = Vec3(-0.1, 0, 0);
  for (auto& c : dc) c.reference[2] = 6000.0;
  dc[1].fzMax = -1.0;
  WrenchDistributor dist(2);
  std::vector<Vec6> out(2, Vec6::Constant(999.0));
  EXPECT_EQ(dist.solve(dc.data(), 2, Vec3::Zero(), out.data()), DistributionStatus::InvalidInput);
  EXPECT_EQ(out[0], (Vec6() << 0, 0, 5000, 0, 0, 0).finished());
  EXPECT_EQ(out[1], Vec6::Zero());
  dc[1].fzMax = 5000.0;
  out.assign(2, Vec6::Constant(999.0));
  EXPECT_EQ(dist.solve(dc.data(), 2, Vec3(NAN, 0, 0), out.data()), DistributionStatus::InvalidInput);
  for (const auto& w : out) EXPECT_EQ(w, (Vec6() << 0, 0, 5000, 0, 0, 0).finished());
}

// 2 and 7. A plan sample with a negative f_max (while the contact set changes) or a NaN is refused: the
// step runs on the last accepted sample, so every contact keeps its own wrench and the commands stay those
// of that sample; the log says so, and the next good sample is taken again.
TEST(BadInput, ARefusedPlanSampleHoldsTheLastAcceptedOne) {
  const Model& m = test::dmcJaxon();
  const PlanSample plan = staticPlan(m, test::sittingLikeConfiguration(m), test::sittingContacts());
  const Measurement meas = test::perfectMeasurement(m, plan);
  OnlineSystem sys(m, OnlineSystemConfig{});
  sys.reset(plan.q);
  for (int k = 0; k < 20; ++k) sys.step(plan, meas);
  const std::vector<Vec6> good = sys.log().distributed;
  const std::vector<JointCommand> goodCmd = sys.step(plan, meas);
  EXPECT_FALSE(sys.log().planRefused);
  const double weight = m.totalMass() * 9.80665;
  PlanSample fzBad = plan;
  fzBad.contacts[m.contactId("rarm_palm")].inContact = false;      // the set changes...
  fzBad.contacts[m.contactId("rleg_thigh_back")].fzMax = -1.0;     // ...and a limit is negative
  PlanSample nanBad = plan;
  nanBad.q[m.idxQ[m.jointId("RARM_JOINT1")]] = NAN;
  PlanSample tauBad = plan;
  tauBad.tau = VecX::Zero(m.numActuated());
  tauBad.tau[2] = std::numeric_limits<double>::infinity();
  long long refusals = 0;
  for (const PlanSample* bad : {&fzBad, &nanBad, &tauBad}) {
    const std::vector<JointCommand>& cmd = sys.step(*bad, meas);
    EXPECT_TRUE(sys.log().planRefused);
    EXPECT_EQ(sys.log().planRefusals, ++refusals);
    for (std::size_t k = 0; k < m.contacts.size(); ++k)
      EXPECT_LT((sys.log().distributed[k] - good[k]).norm(), 1e-6 * weight) << m.contacts[k].name;
    for (std::size_t j = 0; j < cmd.size(); ++j) {
      EXPECT_EQ(cmd[j].qRef, goodCmd[j].qRef) << j;
      EXPECT_NEAR(cmd[j].tauRef, goodCmd[j].tauRef, 1e-6) << j;
    }
  }
  sys.step(plan, meas);
  EXPECT_FALSE(sys.log().planRefused);
}

// 7. Before any accepted sample the held one is reset()'s q0 at rest with no contact: finite commands that
// hold q0, nothing distributed.
TEST(BadInput, ARefusedFirstPlanSampleHoldsTheResetPosture) {
  const Model& m = test::dmcJaxon();
  const PlanSample plan = staticPlan(m, test::sittingLikeConfiguration(m), test::sittingContacts());
  OnlineSystem sys(m, OnlineSystemConfig{});
  sys.reset(plan.q);
  PlanSample bad = plan;
  bad.v[8] = NAN;
  const std::vector<JointCommand>& cmd = sys.step(bad, test::perfectMeasurement(m, plan));
  EXPECT_TRUE(sys.log().planRefused);
  for (std::size_t j = 0; j < cmd.size(); ++j) {
    EXPECT_EQ(cmd[j].qRef, plan.q[m.idxQ[m.actuated[j]]]) << j;
    EXPECT_EQ(cmd[j].dqRef, 0.0) << j;
    EXPECT_TRUE(std::isfinite(cmd[j].tauRef)) << j;
  }
  for (const auto& w : sys.log().distributed) EXPECT_EQ(w, Vec6::Zero());
}

// 7b. Reset with the plan's first sample, a refused first step keeps that sample's supports: the same
// distribution and commands as the first sample itself gives (it is at rest), not a robot without contacts.
// A first sample that would itself be refused is not held, and wrong sizes are the caller's bug.
TEST(BadInput, ARefusedFirstPlanSampleAfterAResetWithTheFirstSampleKeepsItsSupports) {
  const Model& m = test::dmcJaxon();
  const PlanSample plan = staticPlan(m, test::sittingLikeConfiguration(m), test::sittingContacts());
  const Measurement meas = test::perfectMeasurement(m, plan);
  OnlineSystem good(m, OnlineSystemConfig{});
  good.reset(plan);
  const std::vector<JointCommand> goodCmd = good.step(plan, meas);
  const std::vector<Vec6> goodW = good.log().distributed;
  OnlineSystem sys(m, OnlineSystemConfig{});
  sys.reset(plan);
  PlanSample bad = plan;
  bad.v[8] = NAN;
  const std::vector<JointCommand>& cmd = sys.step(bad, meas);
  ASSERT_TRUE(sys.log().planRefused);
  const double weight = m.totalMass() * 9.80665;
  double carried = 0;
  for (std::size_t k = 0; k < m.contacts.size(); ++k) {
    EXPECT_LT((sys.log().distributed[k] - goodW[k]).norm(), 1e-9 * weight) << m.contacts[k].name;
    carried += sys.log().distributed[k][2];
  }
  EXPECT_GT(carried, 0.5 * weight);  // it is the supports that carry the robot
  for (std::size_t j = 0; j < cmd.size(); ++j) EXPECT_NEAR(cmd[j].tauRef, goodCmd[j].tauRef, 1e-9 * weight) << j;

  OnlineSystem refusedFirst(m, OnlineSystemConfig{});
  refusedFirst.reset(bad);  // not held: q0 at rest, no contact
  refusedFirst.step(bad, meas);
  for (const auto& w : refusedFirst.log().distributed) EXPECT_EQ(w, Vec6::Zero());
  PlanSample wrong = plan;
  wrong.contacts.pop_back();
  expectArgument([&] { sys.reset(wrong); }, "OnlineSystem::reset: first.contacts has size");
}

// 7c. A rate (a joint's dq, the gyro) that was not finite for a few periods is differentiated over the
// whole gap, and the first good sample after reset() has no derivative (none from the zero the filter
// started from): after the gap the acceleration estimate is the uninterrupted ramp's. Differentiating the
// gap's end over one period would read 6x the slope; the first sample against zero, 0.1 / dt.
TEST(BadInput, ARateGapIsDifferentiatedOverItsLength) {
  const Model& m = test::dmcJaxon();
  const PlanSample plan = staticPlan(m, test::sittingLikeConfiguration(m), test::sittingContacts());
  const OnlineSystemConfig cfg;
  const double dt = cfg.dt, slope = 2.0;  // rad/s^2, on one joint and about the root's y axis
  const int j = 3;
  const Index iv = m.idxV[m.actuated[j]];
  auto run = [&](bool gap, std::vector<double>& joint, std::vector<Vec3>& root) {
    OnlineSystem sys(m, cfg);
    sys.reset(plan);
    Measurement meas = test::perfectMeasurement(m, plan);
    const Vec3 gyro0 = meas.gyro;
    for (int k = 0; k < 260; ++k) {
      meas.dq[j] = 0.1 + slope * dt * k;
      meas.gyro = gyro0 + Vec3(0, 0.1 + slope * dt * k, 0);
      const bool hole = gap && (k == 0 || (k >= 200 && k < 205));
      if (hole) meas.dq[j] = NAN;
      if (hole) meas.gyro.y() = NAN;
      sys.step(plan, meas);
      joint.push_back(sys.estimatedAcceleration()[iv]);
      root.push_back(sys.estimatedAcceleration().segment<3>(3));  // the root's angular acceleration
    }
  };
  std::vector<double> ja, jg;
  std::vector<Vec3> ra, rg;
  run(false, ja, ra);
  run(true, jg, rg);
  EXPECT_EQ(jg[1], 0.0);  // the first good sample: no derivative yet
  EXPECT_NEAR(ja[199], slope, 1e-9);
  EXPECT_NEAR(ra[199].norm(), slope, 1e-6);
  for (int k = 205; k < 260; ++k) {
    EXPECT_NEAR(jg[k], ja[k], 1e-9) << k;
    EXPECT_LT((rg[k] - ra[k]).norm(), 1e-6) << k;
  }
}

// 12. A plan whose contacts carry less than minZmpForce has no reference ZMP: the last valid one is held
// (not the world origin) and the log says it is not the plan's.
TEST(BadInput, AReferenceZmpWithoutLoadHoldsTheLastValidOne) {
  const Model& m = test::dmcJaxon();
  VecX q0 = test::sittingLikeConfiguration(m);
  q0.head<2>() = Eigen::Vector2d(0.3, 0.2);  // away from the world origin
  const PlanSample plan = staticPlan(m, q0, test::sittingContacts());
  const Measurement meas = test::perfectMeasurement(m, plan);
  OnlineSystem sys(m, OnlineSystemConfig{});
  sys.reset(plan.q);
  for (int k = 0; k < 5; ++k) sys.step(plan, meas);
  ASSERT_TRUE(sys.log().zmpRefValid);
  const Vec3 last = sys.log().zmpRef;
  ASSERT_GT(last.head<2>().norm(), 0.05);  // far from the origin: a jump there would show
  PlanSample light = plan;
  for (auto& c : light.contacts) c.wrench *= 1e-3;  // 1.2 N in all, below minZmpForce (20 N)
  sys.step(light, meas);
  EXPECT_FALSE(sys.log().zmpRefValid);
  EXPECT_NEAR(sys.log().zmpRef.x(), last.x(), 1e-12);
  EXPECT_NEAR(sys.log().zmpRef.y(), last.y(), 1e-12);
  // Before any valid one: the reference CoM's ground projection.
  OnlineSystem fresh(m, OnlineSystemConfig{});
  fresh.reset(plan.q);
  fresh.step(light, meas);
  EXPECT_FALSE(fresh.log().zmpRefValid);
  Data d(m);
  const Vec3 com = centerOfMass(m, d, plan.q);
  EXPECT_NEAR(fresh.log().zmpRef.x(), com.x(), 1e-12);
  EXPECT_NEAR(fresh.log().zmpRef.y(), com.y(), 1e-12);
}

// 7. A non-finite point is outside the support region and cannot be projected; a NaN f_max stays NaN (the
// distribution refuses it) rather than becoming the contact's max_normal_force.
TEST(BadInput, NonFinitePointsAreOutsideTheSupportAndANaNLimitStaysNaN) {
  SupportPolygon<16> s;
  s.addRectangle(SE3(), 0.2, 0.2);
  EXPECT_TRUE(s.contains(0.0, 0.0));
  EXPECT_FALSE(s.contains(NAN, 0.0));
  EXPECT_FALSE(s.contains(0.0, std::numeric_limits<double>::infinity()));
  double x = NAN, y = 0.0;
  EXPECT_FALSE(s.project(x, y));
  EXPECT_TRUE(std::isnan(x));
  EXPECT_FALSE(s.addPoint(NAN, 0.0));
  SE3 bad;
  bad.p = Vec3(NAN, 0, 0);
  EXPECT_FALSE(s.addRectangle(bad, 0.1, 0.1));
  EXPECT_EQ(s.hull(), 4);  // the refused corners are not in it
  ContactSurface c;
  c.maxNormalForce = 100.0;
  EXPECT_TRUE(std::isnan(c.limitFz(NAN)));
  EXPECT_EQ(c.limitFz(50.0), 50.0);
  EXPECT_EQ(c.limitFz(200.0), 100.0);
}

// 8. A NaN sample is skipped (and counted) by the offset calibration: the offset is the good samples'
// mean, exactly as without it. setOffset checks size and finiteness; a bad frame is refused.
TEST(BadInput, TheOffsetCalibrationSkipsNonFiniteSamples) {
  const Model& m = test::dmcJaxon();
  const PlanSample plan = staticPlan(m, test::sittingLikeConfiguration(m), test::sittingContacts());
  std::vector<EstimatedContact> est;
  for (const char* c : {"rleg_thigh_back", "lleg_thigh_back"}) {
    const ContactSurface& cs = m.contacts[m.contactId(c)];
    est.push_back({cs.frame, cs.size_x, cs.size_y, 0.8, 5000.0});
  }
  std::vector<Index> sensors;
  for (const auto& f : m.forceSensors) sensors.push_back(f.frame);
  ContactWrenchEstimator a(m, est, sensors), b(m, est, sensors);
  const VecX zero = VecX::Zero(m.nv);
  std::mt19937_64 rng(4);
  const std::vector<Vec6> ws(sensors.size(), Vec6::Zero());
  VecX nanTau = zero;
  nanTau[10] = NAN;
  for (int k = 0; k < 3; ++k) {
    const VecX tau = test::randomVector(m.nv, rng, 5.0);
    a.addOffsetSample(plan.q, zero, zero, tau, ws.data());
    EXPECT_EQ(b.addOffsetSample(plan.q, zero, zero, tau, ws.data()), k + 1);
    if (k == 1) {
      EXPECT_EQ(b.addOffsetSample(plan.q, zero, zero, nanTau, ws.data()), 2);
    }
  }
  EXPECT_EQ(b.offsetSamplesSkipped(), 1);
  EXPECT_TRUE(a.finishOffsetCalibration());
  EXPECT_TRUE(b.finishOffsetCalibration());
  EXPECT_TRUE(b.offset().allFinite());
  EXPECT_EQ(b.offset(), a.offset());
  EXPECT_EQ(b.offsetSamplesSkipped(), 0);
  EXPECT_FALSE(b.finishOffsetCalibration());  // no sample: the offset is kept
  EXPECT_EQ(b.offset(), a.offset());
  EXPECT_THROW(b.setOffset(VecX::Zero(3)), std::invalid_argument);
  EXPECT_THROW(b.setOffset(VecX::Constant(m.nv, NAN)), std::invalid_argument);
  EXPECT_EQ(b.offset(), a.offset());
  std::vector<EstimatedContact> badFrame = est;
  badFrame[0].frame = kInvalidIndex;
  EXPECT_THROW(ContactWrenchEstimator(m, badFrame, sensors), std::invalid_argument);
  std::vector<Index> badSensors = sensors;
  badSensors[0] = kInvalidIndex;
  EXPECT_THROW(ContactWrenchEstimator(m, est, badSensors), std::invalid_argument);
}

// 9. Entry checks: a wrong size or a frame / dof index outside the model is std::invalid_argument naming
// the function and the argument, before anything is read.
TEST(BadInput, EntryChecksRefuseWrongSizesAndIndices) {
  const Model& m = test::dmcJaxon();
  Data d(m);
  const VecX q = test::sittingLikeConfiguration(m), zero = VecX::Zero(m.nv);
  OnlineSystem sys(m, OnlineSystemConfig{});
  expectArgument([&] { sys.reset(VecX::Zero(3)); }, "OnlineSystem::reset: q0 has size 3");
  VecX nanQ = q;
  nanQ[9] = NAN;  // the posture a refused sample would fall back to
  expectArgument([&] { sys.reset(nanQ); }, "OnlineSystem::reset: q0 is not finite");
  VecX shortQ = VecX::Zero(5);
  expectArgument([&] { normalize(m, shortQ); }, "normalize: q has size 5");
  forwardKinematics(m, d, q, zero, zero);
  const Index nf = static_cast<Index>(m.frames.size());
  for (Index f : {kInvalidIndex, nf}) {
    const std::string is = " is " + std::to_string(f) + ", expected an index in [0, " + std::to_string(nf) + ")";
    expectArgument([&] { updateFramePlacement(m, d, f); }, "updateFramePlacement: frame" + is);
    expectArgument([&] { frameVelocity(m, d, f); }, "frameVelocity: frame" + is);
    expectArgument([&] { frameAcceleration(m, d, f); }, "frameAcceleration: frame" + is);
    expectArgument([&] { frameClassicalAcceleration(m, d, f); }, "frameClassicalAcceleration: frame" + is);
    Mat6X J = Mat6X::Zero(6, m.nv);
    computeJointJacobians(m, d, q);
    expectArgument([&] { getFrameJacobian(m, d, f, ReferenceFrame::Local, J); }, "getFrameJacobian: frame" + is);
    const std::vector<FrameWrench> w{{f, Force(Vec3::UnitZ(), Vec3::Zero()), ReferenceFrame::Local}};
    expectArgument([&] { rnea(m, d, q, zero, zero, w.data(), w.size()); }, "rnea: fext[k].frame" + is);
    IkWorkspace ws;
    VecX qi = q;
    IkTask t;
    t.frame = f;
    expectArgument([&] { inverseKinematics(m, d, ws, qi, {t}, {6}); }, "inverseKinematics: tasks[].frame" + is);
  }
  IkWorkspace ws;
  VecX qi = q;
  IkTask t;
  t.frame = m.contacts[0].frame;
  expectArgument([&] { inverseKinematics(m, d, ws, qi, {t}, {m.nv}); }, "inverseKinematics: dofs[] is " + std::to_string(m.nv));
  expectArgument([&] { inverseKinematics(m, d, ws, qi, {t}, {-1}); }, "inverseKinematics: dofs[] is -1");
}

// 4. A contact named twice in a static plan would get two shares of the weight on one wrench.
TEST(BadInput, AStaticPlanRefusesAContactNamedTwice) {
  const Model& m = test::dmcJaxon();
  try {
    staticPlan(m, test::sittingLikeConfiguration(m), {"rarm_palm", "larm_palm", "rleg_thigh_back", "rarm_palm"});
    ADD_FAILURE() << "accepted";
  } catch (const ConfigError& e) {
    expectAll(e.what(), {"rarm_palm", "twice"});
  }
}

// 3. A key twice in one mapping (top level, nested, in a flow map) is an error naming the file, the key
// and the line of the repeat; yaml-cpp alone keeps both and the loader read the first.
TEST(BadInput, DuplicateYamlKeysAreRefusedWithTheirLine) {
  const std::string s = tinyArmSide();
  const std::string top = s + "format: 1\n";
  std::string msg = loadError(writeBeside("dup_top.yaml", top));
  expectAll(msg, {"dup_top.yaml", "'format'", "line " + std::to_string(lineOf(s, "format: 1") + 0) + ")",
                  "line " + std::to_string(1 + static_cast<int>(std::count(s.begin(), s.end(), '\n')))});
  const std::string nested = replaced(s, "  joint3: {motor", "  joint1: {motor: small_motor, gear_ratio: 50}\n  joint3: {motor");
  msg = loadError(writeBeside("dup_nested.yaml", nested));
  expectAll(msg, {"dup_nested.yaml", "'joint1'", "line " + std::to_string(lineOf(nested, "  joint1: {motor: small_motor, gear_ratio: 50}"))});
  const std::string flow = replaced(s, "base_imu: {link: base,", "base_imu: {link: base, link: link3,");
  msg = loadError(writeBeside("dup_flow.yaml", flow));
  expectAll(msg, {"dup_flow.yaml", "'link'", "line " + std::to_string(lineOf(flow, "base_imu:"))});
  EXPECT_NO_THROW(urdf::loadRobot(writeBeside("ok.yaml", s)));
}

// An alias makes a YAML document a graph: the duplicate-key walk visits each collection once, so a cycle
// (x: &a [*a]) does not overflow the stack and an alias bomb (10^9 leaves) does not run for hours, and the
// duplicate after them is still found.
TEST(BadInput, TheDuplicateKeyWalkEndsOnACyclicAliasAndAnAliasBomb) {
  const std::string s = tinyArmSide();
  std::string bomb = "bomb0: &b0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i < 9; ++i) {
    bomb += "bomb" + std::to_string(i) + ": &b" + std::to_string(i) + " [";
    for (int k = 0; k < 10; ++k) bomb += (k ? ", *b" : "*b") + std::to_string(i - 1);
    bomb += "]\n";
  }
  for (const std::string& extra : {std::string("cycle: &a [*a]\n"), bomb}) {
    const std::string msg = loadError(writeBeside("alias.yaml", s + extra + "format: 1\n"));
    expectAll(msg, {"alias.yaml", "'format'", "appears twice"});
  }
}

// 5. A negative URDF effort or velocity limit is refused by name (it became "unbounded"); 0 is still URDF's
// "no limit".
TEST(BadInput, NegativeUrdfLimitsAreRefusedAndZeroMeansNone) {
  const std::string side = tinyArmSide();
  auto withUrdf = [&](const std::string& name, const std::string& urdfText) {
    writeBeside(name + ".urdf", urdfText);
    return writeBeside(name + ".yaml", replaced(side, "urdf: tiny_arm.urdf", "urdf: " + name + ".urdf"));
  };
  const std::string u = tinyArmUrdf();
  expectAll(loadError(withUrdf("neg_effort", replaced(u, "effort=\"40\" velocity=\"3\"", "effort=\"-40\" velocity=\"3\""))),
            {"neg_effort.urdf", "joint1", "negative velocity or effort limit"});
  expectAll(loadError(withUrdf("neg_velocity", replaced(u, "effort=\"20\" velocity=\"3\"", "effort=\"20\" velocity=\"-3\""))),
            {"neg_velocity.urdf", "joint3", "negative velocity or effort limit"});
  const Model m = urdf::loadRobot(withUrdf("zero_effort", replaced(u, "effort=\"40\" velocity=\"3\"", "effort=\"0\" velocity=\"3\"")));
  EXPECT_EQ(m.effortLimit[m.idxV[m.jointId("joint1")]], std::numeric_limits<double>::infinity());
  EXPECT_EQ(m.effortLimit[m.idxV[m.jointId("joint2")]], 40.0);
}

// 6. A posture angle outside its joint's limits is refused, naming the file, the posture and the joint
// (it was clamped later without a word); one at the limit loads.
TEST(BadInput, PostureAnglesOutsideTheJointLimitsAreRefused) {
  const std::string s = tinyArmSide();
  expectAll(loadError(writeBeside("posture_high.yaml", s + "postures:\n  reach:\n    joints: {joint1: 0.5, joint2: 2.1}\n")),
            {"posture_high.yaml", "postures.reach.joints.joint2", "outside the joint's limits", "2.1", "2.0"});
  expectAll(loadError(writeBeside("posture_low.yaml", s + "postures:\n  reach:\n    joints: {joint3: -2.6}\n")),
            {"posture_low.yaml", "postures.reach.joints.joint3", "-2.6"});
  const Model m = urdf::loadRobot(writeBeside("posture_edge.yaml", s + "postures:\n  reach:\n    joints: {joint2: 2.0}\n"));
  ASSERT_EQ(m.postures.size(), 1u);
  EXPECT_EQ(m.postures[0].joints.at(0).value, 2.0);
}

// 10. A bad list item names the file and the item's key, not "(top level)".
TEST(BadInput, ListItemErrorsNameTheFileAndKey) {
  const std::string msg = loadError(writeBeside("size_item.yaml", replaced(tinyArmSide(), "size: [0.05, 0.05]", "size: [abc, 0.05]")));
  expectAll(msg, {"size_item.yaml: contacts.tool_tip.size[0]: 'abc' is not a number"});
  EXPECT_EQ(msg.find("(top level)"), std::string::npos) << msg;
}

// 7. Inputs whose parsing recursed once per level, to a stack overflow (SIGSEGV): elements nested 50,000
// deep (TinyXML's element parser) and a chain of 30,000 links (the builder's walk into bodies). Both are
// refused by a count before the recursion; elements inside a comment do not count, and a
// chain at the limit's scale loads.
TEST(BadInput, DeepNestsAndDeepChainsAreRefusedBeforeTheyRecurse) {
  std::string nest = "<?xml version=\"1.0\"?>\n<robot name=\"x\">";
  for (int i = 0; i < 50000; ++i) nest += "<a>";
  for (int i = 0; i < 50000; ++i) nest += "</a>";
  nest += "</robot>\n";
  auto error = [](const std::string& xml, const std::string& source) {
    try {
      urdf::loadUrdfString(xml, source);
      ADD_FAILURE() << source << " loaded";
    } catch (const DescriptionError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  expectAll(error(nest, "deep_nest.urdf"), {"deep_nest.urdf", "nest more than 100 deep"});
  auto chain = [](int n) {
    std::string u = "<?xml version=\"1.0\"?>\n<robot name=\"chain\">\n";
    for (int i = 0; i <= n; ++i)
      u += "<link name=\"l" + std::to_string(i) + "\"><inertial><mass value=\"1\"/>"
           "<inertia ixx=\"0.01\" iyy=\"0.01\" izz=\"0.01\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial></link>\n";
    for (int i = 0; i < n; ++i)
      u += "<joint name=\"j" + std::to_string(i) + "\" type=\"revolute\"><parent link=\"l" + std::to_string(i) +
           "\"/><child link=\"l" + std::to_string(i + 1) + "\"/><origin xyz=\"0 0 0.1\"/><axis xyz=\"0 0 1\"/>"
           "<limit lower=\"-1\" upper=\"1\" effort=\"10\" velocity=\"1\"/></joint>\n";
    return u + "</robot>\n";
  };
  expectAll(error(chain(30000), "deep_chain.urdf"), {"deep_chain.urdf", "link 'l1001'", "1001 joints below its root", "at most 1000"});
  EXPECT_EQ(urdf::loadUrdfString(chain(1000), "chain_1000.urdf").nv, 1000 + 6);
  std::string commented = tinyArmUrdf();
  std::string deepComment = "<!--";
  for (int i = 0; i < 500; ++i) deepComment += "<a>";
  commented = replaced(commented, "<link", deepComment + " --><link");
  EXPECT_NO_THROW(urdf::loadUrdfString(commented, "commented.urdf"));
}
