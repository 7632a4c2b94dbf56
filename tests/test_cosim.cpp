// The actuator model against its motor data, and the full loop (plant + actuators + firmware + frames).
#include "test_support.hpp"

#include "cosim.hpp"
#include "posture.hpp"
#include "posture_hold.hpp"

#include <chrono>

using namespace dmc;

namespace {
const Model& jaxon() {
  static const Model m = urdf::loadRobot(test::dmcJaxonSide());
  return m;
}
}  // namespace

TEST(Actuator, StallTorqueAndNoLoadSpeedMatchTheMotorData) {
  const Model& m = jaxon();
  sim::ActuatorParams p;
  p.motor = m.motors[m.jointId("RLEG_JOINT3")];
  const double V = p.motor.bus_voltage, ktr = p.motor.torque_constant * p.motor.gear_ratio;
  sim::Actuator a(p, 1);
  for (int k = 0; k < 4000; ++k) a.tick(true, 0.1, 0.0, 25e-6);  // stalled at 10 % duty
  EXPECT_NEAR(a.jointTorque(0.0), ktr * 0.1 * V / p.motor.resistance, 1e-6);
  // No load: the joint spins up until the back-EMF balances the voltage.
  sim::Actuator b(p, 1);
  double w = 0.0;
  const double J = p.motor.reflectedInertia();
  for (int k = 0; k < 400000; ++k) {  // 10 s
    b.tick(true, 0.1, w, 25e-6);
    w += b.jointTorque(w) / J * 25e-6;
  }
  EXPECT_NEAR(w, 0.1 * V / ktr, 1e-3 * 0.1 * V / ktr);
  // Friction opposes motion and the bridge off stops the current.
  p.coulombFriction = 3.0;
  p.viscousFriction = 0.5;
  sim::Actuator c(p, 1);
  EXPECT_NEAR(c.jointTorque(1.0), -3.0 * std::tanh(1.0 / p.frictionSmoothing) - 0.5, 1e-12);
  for (int k = 0; k < 400; ++k) c.tick(true, 0.1, 0.0, 25e-6);
  for (int k = 0; k < 400; ++k) c.tick(false, 0.0, 0.0, 25e-6);
  EXPECT_EQ(c.current(), 0.0);
}

TEST(Cosim, SittingPostureHoldsWithTheFirmwareInTheLoop) {
  const Model& m = jaxon();
  const sim::SceneParams scene;
  sim::Cosim cs(m, test::dmcJaxonUrdf(), scene, sim::CosimParams{});
  const VecX q0 = sim::sittingConfiguration(m, scene.table);
  cs.reset(q0, VecX::Zero(m.nv));
  sim::PostureHold wb(m, q0, sim::ControllerSettings{});
  const auto start = std::chrono::steady_clock::now();
  const double duration = 2.0;
  while (cs.time() < duration - 1e-9) cs.step(wb);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  VecX q, v;
  cs.plant().getState(q, v);
  EXPECT_LT((q.head<3>() - q0.head<3>()).norm(), 0.02);  // the pelvis stays put (m)
  double worstJoint = 0.0;
  for (Index b = 1; b < m.nbodies; ++b) worstJoint = std::max(worstJoint, std::abs(q[m.idxQ[b]] - q0[m.idxQ[b]]));
  EXPECT_LT(worstJoint, 0.05);  // rad: stiff position control against gravity and friction
  for (const auto& s : cs.firmware()) {
    EXPECT_EQ(s.faults, 0);
    EXPECT_EQ(s.mode, DMC_FW_MODE_POSITION);
  }
  EXPECT_EQ(cs.framesRejected(), 0);
  const double weight = m.totalMass() * 9.80665;
  EXPECT_NEAR(cs.plant().totalContactForce().z(), weight, 0.03 * weight);
  RecordProperty("real_time_factor", std::to_string(duration / wall));
  RecordProperty("worst_joint_error_rad", std::to_string(worstJoint));
}
