// The co-simulation's sensors: F/T readings (the contact sums and Simbody's weld reactions of massless
// plates) against the true contact wrench and each other, the IMU against kinematics, and the noise
// model's statistics and determinism.
#include "sim_test_support.hpp"

#include "plant.hpp"
#include "posture.hpp"
#include "sensors.hpp"

#include <memory>

using namespace dmc;

namespace {

/// The true contact wrench of `contact` expressed as the sensor `sensor` should read it.
Vec6 contactInSensorFrame(const Model& m, sim::Plant& p, Index contact, Index sensor) {
  VecX q, v;
  p.getState(q, v);
  Data d(m);
  forwardKinematics(m, d, q);
  updateFramePlacements(m, d);
  const sim::ContactTruth& t = p.contacts()[contact];
  const SE3& S = d.oMf[m.forceSensors[sensor].frame];
  const Vec3 pc = d.oMf[m.contacts[contact].frame].p;
  Vec6 w;
  w << S.R.transpose() * t.force, S.R.transpose() * (t.moment + (pc - S.p).cross(t.force));
  return w;
}
}  // namespace

/// Both ways the plant reads a force sensor: Simbody's reaction of a massless plate welded at the sensor
/// (the reference: it knows nothing of the contact sums) and the default contact sums about the sensor
/// frame. Each must read the true wrench of the sensed contact, as dmc's kinematics places the sensor.
class ForceSensorReading : public ::testing::TestWithParam<bool> {};

TEST_P(ForceSensorReading, ReadsTheTrueContactWrenchAtASensedContact) {
  const Model& m = test::dmcJaxon();
  sim::SceneParams scene;
  scene.sensorPlates = GetParam();
  sim::Plant p(m, test::dmcJaxonUrdf(), scene, 5e-4);
  p.setState(sim::sittingConfiguration(m, scene.table), VecX::Zero(m.nv));
  p.lockJoints(true);
  double worst = 0.0, peak = 0.0;
  for (int k = 0; k < 2000; ++k) {  // 1 s: the landing transient (hands hit the table) and the rest
    p.advance();
    if (k % 10 != 0) continue;
    for (const char* name : {"rarm_palm", "larm_palm"}) {
      const Index c = m.contactId(name);
      const Index s = m.contacts[c].sensor;
      const Vec6 expected = contactInSensorFrame(m, p, c, s);
      const Vec6 read = p.forceSensorWrenches()[s];
      test::keepWorst(worst, (read - expected).norm());
      peak = std::max(peak, expected.head<3>().norm());
    }
  }
  EXPECT_GT(peak, 20.0);  // the hands really carry load
  EXPECT_LT(worst, 1e-6 * peak);
  // The ankle sensors read nothing: the feet hang free.
  EXPECT_LT(p.forceSensorWrenches()[m.contacts[m.contactId("rleg_sole")].sensor].norm(), 1e-9);
  RecordProperty("worst_wrench_error", std::to_string(worst));
}

INSTANTIATE_TEST_SUITE_P(PlatesAndSums, ForceSensorReading, ::testing::Values(true, false),
                         [](const auto& info) { return info.param ? "SimbodyPlateReaction" : "ContactSums"; });

/// The two readings at the very same states, every sensor, through the sitting robot's landing on the
/// table (the hands strike it; the feet hang free) and the rest after it, joints free under gravity.
TEST(ForceSensor, TheContactSumsEqualTheMasslessPlatesReaction) {
  const Model& m = test::dmcJaxon();
  sim::SceneParams scene;
  sim::Plant sums(m, test::dmcJaxonUrdf(), scene, 5e-4);
  scene.sensorPlates = true;
  sim::Plant plates(m, test::dmcJaxonUrdf(), scene, 5e-4);
  VecX q = sim::sittingConfiguration(m, scene.table), v = VecX::Zero(m.nv);
  sums.setState(q, v);
  double worst = 0.0, peak = 0.0;
  for (int k = 0; k < 1000; ++k) {
    sums.advance();
    if (k % 5 != 0) continue;
    sums.getState(q, v);
    plates.setState(q, v, sums.time());
    for (std::size_t s = 0; s < m.forceSensors.size(); ++s) {
      test::keepWorst(worst, (sums.forceSensorWrenches()[s] - plates.forceSensorWrenches()[s]).norm());
      peak = std::max(peak, plates.forceSensorWrenches()[s].head<3>().norm());
    }
  }
  EXPECT_GT(peak, 20.0);
  EXPECT_LT(worst, 1e-9 * peak);
  RecordProperty("worst_difference", std::to_string(worst));
}

/// A sphere on a sensed body loads the body's sensor whichever contact it counts towards (the plant's
/// sphereSensor rule: the sensor measures everything beyond it). Split dmc_jaxon's right palm in two -- a
/// second, unsensed contact 4 cm forward along the hand, nearer to the palm's two front spheres (x = 0.03 m)
/// than the palm's own frame -- and the wrist sensor reads what it read with one palm: as the contact sums,
/// and as the reaction of the plate that the front spheres must then sit on too.
class SplitPalm : public ::testing::TestWithParam<bool> {};

TEST_P(SplitPalm, TheSpheresOfAnUnsensedContactStillLoadTheirBodysSensor) {
  const Model& one = test::dmcJaxon();
  const Model two = test::withSecondContact(one, "rarm_palm", "rarm_palm_front", 0.04);
  const Index palm = one.contactId("rarm_palm");
  sim::SceneParams scene;
  scene.sensorPlates = GetParam();
  const auto a = test::settledSitting(one, test::dmcJaxonUrdf(), scene), b = test::settledSitting(two, test::dmcJaxonUrdf(), scene);
  ASSERT_EQ(a->contacts()[palm].activePoints, 4);
  EXPECT_EQ(b->contacts()[palm].activePoints, 2);
  EXPECT_EQ(b->contacts()[two.contactId("rarm_palm_front")].activePoints, 2);
  const Index s = one.contacts[palm].sensor;
  const Vec6 whole = a->forceSensorWrenches()[s], split = b->forceSensorWrenches()[s];
  EXPECT_GT(whole.head<3>().norm(), 20.0);  // the hand carries load
  EXPECT_LT((split - whole).norm(), 1e-6 * whole.norm());
}

INSTANTIATE_TEST_SUITE_P(PlatesAndSums, SplitPalm, ::testing::Values(true, false),
                         [](const auto& info) { return info.param ? "SimbodyPlateReaction" : "ContactSums"; });

TEST(Imu, ReadsZeroInFreeFallAndGravityAtRest) {
  const Model& m = test::dmcJaxon();
  sim::Plant fall(m, test::dmcJaxonUrdf(), test::emptyScene(), 5e-4);
  VecX q = neutral(m), v = VecX::Zero(m.nv);
  q[2] = 5.0;
  v[0] = 0.2;
  fall.setState(q, v);
  for (int k = 0; k < 100; ++k) fall.advance();
  EXPECT_LT(fall.imus()[0].specificForce.norm(), 1e-9);
  EXPECT_LT(fall.imus()[0].angularVelocity.norm(), 1e-9);

  // Spinning without gravity torque: the gyro reads the root's local angular velocity (the IMU is on the
  // root with identity orientation).
  std::mt19937_64 rng(5);
  v = VecX::Zero(m.nv);
  v.segment<3>(3) = test::randomVector(3, rng, 1.0);
  fall.setState(q, v);
  fall.lockJoints(true);
  for (int k = 0; k < 50; ++k) fall.advance();
  VecX q1, v1;
  fall.getState(q1, v1);
  EXPECT_LT((fall.imus()[0].angularVelocity - v1.segment<3>(3)).norm(), 1e-9);

  const sim::SceneParams scene;
  sim::Plant sit(m, test::dmcJaxonUrdf(), scene, 5e-4);
  sit.setState(sim::sittingConfiguration(m, scene.table), VecX::Zero(m.nv));
  sit.lockJoints(true);
  for (int k = 0; k < 4000; ++k) sit.advance();
  // Still rocking a little on the compliant contacts: compare with a central difference of the IMU
  // point's velocity (independent of Simbody's acceleration kinematics), and with gravity alone.
  const Vec3 v0 = sit.imus()[0].velocity;
  sit.advance();
  const sim::ImuTruth t = sit.imus()[0];
  sit.advance();
  const Vec3 v2 = sit.imus()[0].velocity;
  const Vec3 a = (v2 - v0) / (2 * 5e-4);
  const Vec3 fd = t.rotation.transpose() * (a - m.gravity);
  EXPECT_LT((t.specificForce - fd).norm(), 1e-3 * 9.80665);
  EXPECT_LT((t.specificForce - t.rotation.transpose() * Vec3(0, 0, 9.80665)).norm(), 0.02 * 9.80665);
  EXPECT_LT(t.angularVelocity.norm(), 0.05);
}

// With the joints free the rotor inertias (the armature solve, which Simbody does not see) shape every
// acceleration: the IMU must read the acceleration the plant integrates. Reference: a central difference of
// the IMU point's velocity while the robot, falling free, swings its joints under constant torques (the
// specific force is then the pelvis' reaction to them alone; no contact, so the difference is smooth).
TEST(Imu, ReadsTheAccelerationThePlantIntegratesWhileTheJointsAccelerate) {
  const Model& m = test::dmcJaxon();
  const double h = 5e-4;
  sim::Plant p(m, test::dmcJaxonUrdf(), test::emptyScene(), h);
  VecX q = neutral(m);
  q[2] = 5.0;
  p.setState(q, VecX::Zero(m.nv));
  std::mt19937_64 rng(3);
  p.setJointTorques(test::randomVector(m.numActuated(), rng, 20.0));  // N m
  double worst = 0, largest = 0;
  for (int k = 0; k < 200; ++k) {
    const Vec3 v0 = p.imus()[0].velocity;
    p.advance();
    const sim::ImuTruth t = p.imus()[0];
    p.advance();
    const Vec3 v2 = p.imus()[0].velocity;
    const Vec3 fd = t.rotation.transpose() * ((v2 - v0) / (2 * h) - m.gravity);
    test::keepWorst(worst, (t.specificForce - fd).norm());
    largest = std::max(largest, t.specificForce.norm());
  }
  EXPECT_GT(largest, 0.5);           // the pelvis really accelerates (m/s^2)
  EXPECT_LT(worst, 0.03 * largest);  // 1.5 % here; Simbody's own accelerations were 80 % off
  RecordProperty("worst_mps2", std::to_string(worst));
  RecordProperty("largest_mps2", std::to_string(largest));
}

TEST(SensorModel, NoiseAndBiasHaveTheConfiguredStatisticsAndFollowTheSeed) {
  const Model& m = test::dmcJaxon();
  sim::Plant p(m, test::dmcJaxonUrdf(), test::emptyScene(), 5e-4);
  VecX q = neutral(m);
  q[2] = 5.0;
  p.setState(q, VecX::Zero(m.nv));  // at t = 0 in free fall: every true reading is zero
  sim::SensorNoise n;
  n.forceN = 2.0;
  n.momentNm = 0.1;
  n.forceBiasN = 0.0;
  n.accelMps2 = 0.05;
  n.accelBiasMps2 = 0.0;
  n.gyroRadps = 0.01;
  n.gyroBiasRadps = 0.0;
  sim::SensorModel a(m, n, 7), b(m, n, 7), c(m, n, 8);
  sim::SensorReadings ra, rb, rc;
  const int N = 4000;
  double sf = 0, sf2 = 0, sn2 = 0, sa2 = 0, sg2 = 0;
  bool identical = true, differs = false;
  for (int k = 0; k < N; ++k) {
    a.sample(p, ra);
    b.sample(p, rb);
    c.sample(p, rc);
    identical = identical && ra.forceSensors == rb.forceSensors && ra.imus[0].accel == rb.imus[0].accel &&
                ra.imus[0].gyro == rb.imus[0].gyro;
    differs = differs || ra.forceSensors[0] != rc.forceSensors[0];
    sf += ra.forceSensors[1][2];
    sf2 += ra.forceSensors[1][2] * ra.forceSensors[1][2];
    sn2 += ra.forceSensors[2][4] * ra.forceSensors[2][4];
    sa2 += ra.imus[0].accel.squaredNorm() / 3;
    sg2 += ra.imus[0].gyro.squaredNorm() / 3;
  }
  EXPECT_TRUE(identical);
  EXPECT_TRUE(differs);
  EXPECT_NEAR(sf / N, 0.0, 4 * 2.0 / std::sqrt(N));  // unbiased
  EXPECT_NEAR(std::sqrt(sf2 / N), 2.0, 0.05 * 2.0);
  EXPECT_NEAR(std::sqrt(sn2 / N), 0.1, 0.05 * 0.1);
  EXPECT_NEAR(std::sqrt(sa2 / N), 0.05, 0.05 * 0.05);
  EXPECT_NEAR(std::sqrt(sg2 / N), 0.01, 0.05 * 0.01);

  // A bias is constant within a run and redrawn per seed.
  n.accelBiasMps2 = 1.0;
  n.accelMps2 = 0.0;
  sim::SensorModel d(m, n, 11), e(m, n, 12);
  sim::SensorReadings r1, r2, r3;
  d.sample(p, r1);
  d.sample(p, r2);
  e.sample(p, r3);
  EXPECT_EQ(r1.imus[0].accel, r2.imus[0].accel);
  EXPECT_GT(r1.imus[0].accel.norm(), 0.0);
  EXPECT_NE(r1.imus[0].accel, r3.imus[0].accel);
}
