// Physics checks of the Simbody plant: free fall, energy conservation, and static sitting on the table.
#include "sim_test_support.hpp"

#include "plant.hpp"
#include "posture.hpp"
#include "robot.hpp"

#include <dmc/crba.hpp>

#include <cstdio>

using namespace dmc;

// Kutta's third-order method integrates the parabola exactly; the (contact-implicit) semi-implicit Euler
// step -- nothing touches, so it is the symplectic Euler -- falls by exactly g (t^2 + h t) / 2.
TEST(Plant, FreeFallIsExactlyBallistic) {
  const Model& m = test::dmcJaxon();
  for (const sim::Integrator integrator : {sim::Integrator::Kutta3, sim::Integrator::LinearlyImplicitEuler}) {
    sim::SceneParams scene = test::emptyScene();
    scene.integrator = integrator;
    const double h = 5e-4;
    sim::Plant p(m, test::dmcJaxonUrdf(), scene, h);
    VecX q = neutral(m), v = VecX::Zero(m.nv);
    q[2] = 10.0;
    v[0] = 0.3;  // sideways drift (root frame = world at identity orientation)
    p.setState(q, v);
    for (int k = 0; k < 1000; ++k) p.advance();  // 0.5 s
    VecX q1, v1;
    p.getState(q1, v1);
    const double t = 0.5, g = 9.80665, lag = integrator == sim::Integrator::Kutta3 ? 0.0 : h * t;
    EXPECT_NEAR(p.time(), t, 1e-12);
    EXPECT_NEAR(q1[2], 10.0 - 0.5 * g * (t * t + lag), 1e-9);
    EXPECT_NEAR(q1[0], 0.3 * t, 1e-9);
    EXPECT_NEAR(v1[2], -g * t, 1e-9);
    EXPECT_LT((q1.tail(m.numActuated())).norm(), 1e-9);  // no internal motion under uniform gravity
  }
}

// The multibody dynamics conserve energy (Kutta's third-order method at 0.25 ms: to 1e-6).
TEST(Plant, EnergyIsConservedWithoutActuationOrFriction) {
  const Model& m = test::dmcJaxon();
  sim::SceneParams scene = test::emptyScene();
  scene.integrator = sim::Integrator::Kutta3;
  sim::Plant p(m, test::dmcJaxonUrdf(), scene, 2.5e-4);
  std::mt19937_64 rng(3);
  VecX q = neutral(m), v = test::randomVector(m.nv, rng, 0.5);
  q[2] = 5.0;
  p.setState(q, v);
  const double e0 = p.energy();
  double worst = 0.0;
  for (int k = 0; k < 4000; ++k) {  // 1 s of tumbling with every joint swinging
    p.advance();
    test::keepWorst(worst, std::abs(p.energy() - e0));
  }
  VecX q1, v1;
  p.getState(q1, v1);
  Data d(m);
  const double kinetic = kineticEnergy(m, d, q1, v1);
  EXPECT_GT(kinetic, 1.0);                                // it really moves
  EXPECT_LT(worst, 1e-6 * (std::abs(e0) + kinetic));      // RK3 at 0.25 ms
  RecordProperty("energy_drift_J", std::to_string(worst));
}

// The default step leaves gravity to dmc's RNEA and switches Simbody's gravity element off: the energy still
// counts gravity's potential, as Simbody computes it with the element on.
TEST(Plant, TheEnergyCountsGravityWithSimbodysElementOff) {
  const Model& m = test::dmcJaxon();
  const sim::SceneParams scene;  // the default path: contact-implicit Euler from the inverse dynamics
  sim::Plant p(m, test::dmcJaxonUrdf(), scene, 5e-4);
  VecX q = sim::sittingConfiguration(m, scene.table), v = VecX::Zero(m.nv);
  q[2] += 0.3;  // above the table, falling
  v[2] = -0.2;
  p.setState(q, v);
  p.advance();
  ASSERT_FALSE(p.simbodyGravityOn()) << "the default step must take gravity from the RNEA";
  SimTK::State s = p.state();
  double rotors = 0.0;  // what Simbody does not model
  for (int i = 0; i < s.getNU(); ++i) rotors += 0.5 * p.armature()[i] * s.getU()[i] * s.getU()[i];
  p.tree().gravity->setMagnitude(s, p.tree().gravity->getDefaultMagnitude());
  p.tree().system.realize(s, SimTK::Stage::Dynamics);
  const double simbody = p.tree().system.calcKineticEnergy(s) + p.tree().system.calcPotentialEnergy(s) + rotors;
  const double weight = m.totalMass() * 9.80665 * q[2];
  EXPECT_GT(std::abs(simbody), 0.1 * weight);  // gravity's share is in it
  EXPECT_NEAR(p.energy(), simbody, 1e-12 * weight);
  EXPECT_FALSE(p.simbodyGravityOn());  // energy() left the element as it was
}

TEST(Plant, SittingStillTheContactsCarryTheWholeWeight) {
  const Model& m = test::dmcJaxon();
  const sim::SceneParams scene;  // ground and table
  sim::Plant p(m, test::dmcJaxonUrdf(), scene, 5e-4);
  const VecX q = sim::sittingConfiguration(m, scene.table);
  p.setState(q, VecX::Zero(m.nv));
  p.lockJoints(true);
  Vec3 f = Vec3::Zero();
  int n = 0;
  for (int k = 0; k < 6000; ++k) {  // 3 s: drop 1 mm, settle, then average the last second
    p.advance();
    if (k >= 4000) { f += p.totalContactForce(); ++n; }
  }
  f /= n;
  const double weight = m.totalMass() * 9.80665;
  EXPECT_NEAR(f.z(), weight, 0.01 * weight);
  EXPECT_LT(std::hypot(f.x(), f.y()), 0.01 * weight);
  // The weight rests on the thighs (named, unsensed contacts) and the pelvis spheres, not on the feet.
  const auto& c = p.contacts();
  const double thighs = c[m.contactId("rleg_thigh_back")].force.z() + c[m.contactId("lleg_thigh_back")].force.z();
  EXPECT_GT(thighs, 0.2 * weight);
  EXPECT_EQ(c[m.contactId("rleg_sole")].activePoints, 0);
  VecX q1, v1;
  p.getState(q1, v1);
  EXPECT_LT(v1.norm(), 1e-2);  // at rest
  RecordProperty("sitting_normal_force_N", std::to_string(f.z()));
  RecordProperty("weight_N", std::to_string(weight));
}

// A body may carry several named contacts (a heel and a toe; two patches of one thigh): each sphere's force
// counts towards the contact whose frame is nearest it. Split dmc_jaxon's right thigh in two -- a second
// contact 0.12 m further down the thigh (0.295 m below the hip), where only the last of its four spheres
// (0.04, 0.13, 0.22, 0.31 m) is nearer to it -- and the two share exactly what the one carried, three
// spheres and one.
TEST(Plant, ASpheresForceCountsTowardsTheNearestContactOfItsBody) {
  const Model& one = test::dmcJaxon();
  const Model two = test::withSecondContact(one, "rleg_thigh_back", "rleg_thigh_knee", 0.12);  // x: down the thigh
  const sim::SceneParams scene;
  const auto a = test::settledSitting(one, test::dmcJaxonUrdf(), scene), b = test::settledSitting(two, test::dmcJaxonUrdf(), scene);
  const double whole = a->contacts()[one.contactId("rleg_thigh_back")].force.z();
  const auto& split = b->contacts();
  const sim::ContactTruth &hip = split[two.contactId("rleg_thigh_back")], &end = split[two.contactId("rleg_thigh_knee")];
  EXPECT_GT(whole, 100.0);
  ASSERT_EQ(a->contacts()[one.contactId("rleg_thigh_back")].activePoints, 4);
  EXPECT_EQ(hip.activePoints, 3);
  EXPECT_EQ(end.activePoints, 1);
  EXPECT_NEAR(hip.force.z() + end.force.z(), whole, 1e-6 * whole);
}

// Simbody has no armature: the plant solves (M + D) udot = f itself (see plant.hpp). Check it against
// Simbody's own mass matrix and accelerations at random states with random torques.
TEST(Plant, ArmatureAccelerationsSolveMassPlusRotorInertia) {
  const Model& m = test::dmcJaxon();
  sim::Plant p(m, test::dmcJaxonUrdf(), test::emptyScene(), 5e-4, /*reflectedRotorInertia=*/true);
  std::mt19937_64 rng(11);
  double worst = 0.0, effect = 0.0;
  for (int sample = 0; sample < 20; ++sample) {
    p.setState(randomConfiguration(m, rng), test::randomVector(m.nv, rng, 1.0));
    p.setJointTorques(test::randomVector(m.numActuated(), rng, 20.0));
    const SimTK::Vector udot = p.udot();
    const SimTK::State& s = p.state();
    const SimTK::Vector udotSimbody = s.getUDot();  // M^-1 f, no rotors
    SimTK::Matrix M;
    p.tree().matter.calcM(s, M);
    const SimTK::Vector f = M * udotSimbody;
    SimTK::Vector lhs = M * udot;
    for (int i = 0; i < lhs.size(); ++i) lhs[i] += p.armature()[i] * udot[i];
    test::keepWorst(worst, (lhs - f).norm() / f.norm());
    test::keepWorst(effect, (udot - udotSimbody).norm() / udotSimbody.norm());
  }
  EXPECT_LT(worst, 1e-10);
  EXPECT_GT(effect, 0.1);  // the rotors matter: JAXON's reflected inertias dwarf most links
  RecordProperty("armature_residual_rel", std::to_string(worst));
  // The armature itself, from the model's motors rather than the plant: each actuated joint's Simbody
  // coordinate (found by moving that joint alone through setState's map) carries r^2 J_rotor, the root's
  // none, so a wrong magnitude or index fails here although the solve above stays self-consistent.
  double sum = 0.0;
  for (const Index b : m.actuated) {
    VecX v = VecX::Zero(m.nv);
    v[m.idxV[b]] = 1.0;
    p.setState(sim::sittingConfiguration(m, sim::TableParams{}), v);
    const SimTK::Vector& u = p.state().getU();
    int moved = -1, count = 0;
    for (int i = 0; i < u.size(); ++i)
      if (std::abs(u[i]) > 1e-12) { moved = i; ++count; }
    ASSERT_EQ(count, 1) << m.jointNames[b];
    EXPECT_NEAR(p.armature()[moved], m.motors[b].reflectedInertia(), 1e-12 * m.motors[b].reflectedInertia()) << m.jointNames[b];
    EXPECT_GT(m.motors[b].reflectedInertia(), 0.0) << m.jointNames[b];
  }
  for (int i = 0; i < p.armature().size(); ++i) sum += p.armature()[i];
  double expected = 0.0;
  for (const Index b : m.actuated) expected += m.motors[b].reflectedInertia();
  EXPECT_NEAR(sum, expected, 1e-12 * expected);  // and nothing on the root's six
}

// A step that starts where the frame's sensors evaluated the dynamics reuses that evaluation, corrected
// for the step's new joint torques (sim/plant.hpp, reuse_sensed_dynamics): the state after the step is a
// fresh evaluation's to rounding, on the table (contacts, friction) with random rates and torques. Both
// sensing paths: the inverse dynamics (the contact-implicit Euler's default, Plant::sensesFromForces) and
// Simbody's forward dynamics (every other integrator, and plant.inverse_dynamics false).
namespace {
void expectSensedStartEqualsFresh(const sim::Robot& robot) {
  const Model& m = robot.model;
  std::mt19937_64 rng(5);
  for (sim::Integrator integrator : {sim::Integrator::SemiImplicitEuler, sim::Integrator::Kutta3,
                                     sim::Integrator::LinearlyImplicitEuler, sim::Integrator::Rosenbrock2}) {
    for (bool inverseDynamics : {true, false}) {
      sim::SceneParams reuse, fresh;
      reuse.integrator = fresh.integrator = integrator;
      reuse.inverseDynamicsStart = fresh.inverseDynamicsStart = inverseDynamics;
      reuse.reuseSensedDynamics = true;
      fresh.reuseSensedDynamics = false;
      sim::Plant a(m, robot.urdf, reuse, 5e-4, true), b(m, robot.urdf, fresh, 5e-4, true);
      EXPECT_EQ(a.sensesFromForces(), inverseDynamics && integrator == sim::Integrator::LinearlyImplicitEuler);
      const VecX q = sim::sittingConfiguration(m, reuse.table), v = test::randomVector(m.nv, rng, 0.3);
      a.setState(q, v);
      b.setState(q, v);
      for (int k = 0; k < 20; ++k) {
        const VecX before = test::randomVector(m.numActuated(), rng, 30.0);
        const VecX after = test::randomVector(m.numActuated(), rng, 30.0);
        for (sim::Plant* p : {&a, &b}) {
          p->setJointTorques(before);
          p->imus();  // a frame: the sensors evaluate the dynamics with the previous torques
          p->setJointTorques(after);
          p->advance();
        }
        VecX qa, va, qb, vb;
        a.getState(qa, va);
        b.getState(qb, vb);
        EXPECT_LT((va - vb).norm(), 1e-9 * (1.0 + vb.norm())) << robot.sideFile << " step " << k;
        EXPECT_LT((qa - qb).norm(), 1e-12 * (1.0 + qb.norm())) << robot.sideFile << " step " << k;
        b.setState(qa, va, a.time());  // compare each step from the same state
      }
      EXPECT_EQ(a.startsFromSensed(), 20);
      EXPECT_EQ(b.startsFromSensed(), 0);
    }
  }
}
}  // namespace

// The frame's IMU readings from the inverse dynamics (the plant's RNEA on Simbody's forces), one tree solve
// and the plant's forward pass (the default, Plant::sensesFromForces) are Simbody's forward dynamics' plus
// the armature correction (plant.inverse_dynamics false): on the table with random rates and torques, and
// with the IMU's acceleration well away from g.
TEST(Plant, TheSensorsReadTheSameFromTheInverseDynamics) {
  const std::shared_ptr<const sim::Robot> robot = sim::Robot::load(test::dmcJaxonSide());
  const Model& m = robot->model;
  std::mt19937_64 rng(23);
  sim::SceneParams byForces, forward;
  forward.inverseDynamicsStart = false;
  sim::Plant a(m, robot->urdf, byForces, 5e-4, true), b(m, robot->urdf, forward, 5e-4, true);
  ASSERT_TRUE(a.sensesFromForces());
  ASSERT_FALSE(b.sensesFromForces());
  const VecX q0 = sim::sittingConfiguration(m, byForces.table);
  double worst = 0.0, moved = 0.0;
  for (int k = 0; k < 10; ++k) {
    const VecX v = test::randomVector(m.nv, rng, 0.5), tau = test::randomVector(m.numActuated(), rng, 40.0);
    for (sim::Plant* p : {&a, &b}) {
      p->setState(q0, v, 0.01 * k);
      p->setJointTorques(tau);
    }
    const sim::ImuTruth ta = a.imus().at(0), tb = b.imus().at(0);
    test::keepWorst(worst, (ta.specificForce - tb.specificForce).norm() / tb.specificForce.norm());
    EXPECT_LT((ta.angularVelocity - tb.angularVelocity).norm(), 1e-12 * (1.0 + tb.angularVelocity.norm()));
    EXPECT_LT((ta.velocity - tb.velocity).norm(), 1e-12 * (1.0 + tb.velocity.norm()));
    moved = std::max(moved, (tb.specificForce - tb.rotation.transpose() * -m.gravity).norm());
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_GT(moved, 1.0);  // m/s^2: the accelerations are the dynamics', not the gravity alone
  char rel[32];
  std::snprintf(rel, sizeof rel, "%.3g", worst);
  RecordProperty("imu_specific_force_rel", rel);
}

// The inverse dynamics at zero acceleration that the default step and the frames' sensors solve against
// (the plant's own RNEA on Simbody's applied forces, Plant::forcesLessBias) is Simbody's own
// calcResidualForceIgnoringConstraints, T^T (f - c), on the table (contacts, friction) with random rates
// and torques and a push on a link that is merged into its parent's body by default: on the default tree,
// with a welded body per fixed link (the push's moment moved to the parent's origin), with the force
// sensors' plates (a plate's contact forces belong to its link), and with the plant's own inertias (link
// edits and payloads, also on merged links). Each state is one step in, so the push acts.
TEST(Plant, ItsForcesLessBiasAreSimbodysInverseDynamics) {
  const auto loaded = sim::Robot::load(test::dmcJaxonSide());
  const Model& m = loaded->model;
  sim::PlantErrors errors;
  errors.links.push_back({m.bodyNames[3], 1.2, Vec3(0.01, -0.02, 0.03), 1.5});
  errors.links.push_back({"RARM_HAND", 1.3, Vec3(0.02, 0.01, -0.03), 0.8});
  errors.payloads.push_back({"HEAD_CAMERA", 1.5, Vec3(0.05, 0.0, 0.02)});
  std::mt19937_64 rng(29);
  for (int variant = 0; variant < 4; ++variant) {
    sim::SceneParams scene;
    scene.mergeFixedLinks = variant != 1;
    scene.sensorPlates = variant == 2;
    scene.disturbances.push_back({"RARM_HAND", Vec3(0.02, 0.01, -0.03), Vec3(30.0, -20.0, 50.0), 0.0, 10.0});
    sim::Plant p(m, loaded->urdf, scene, 5e-4, true, variant == 3 ? errors : sim::PlantErrors{});
    const VecX q0 = sim::sittingConfiguration(m, scene.table);
    double worst = 0.0, scale = 0.0, plates = 0.0;
    for (int k = 0; k < 5; ++k) {
      VecX q = q0;
      q.segment(7, m.nq - 7) += test::randomVector(m.nq - 7, rng, 0.05);
      p.setState(q, test::randomVector(m.nv, rng, 0.5), 0.01 * k);
      p.setJointTorques(test::randomVector(m.numActuated(), rng, 40.0));
      p.advance();  // the push is applied in the step
      ASSERT_GT(p.disturbanceForce().norm(), 1.0) << "variant " << variant << ": the push must act";
      VecX qs, vs;
      p.getState(qs, vs);
      const VecX mine = p.forcesLessBias();
      // Simbody's inverse dynamics with its own gravity (the plant's state has it off for forcesLessBias).
      ASSERT_FALSE(p.simbodyGravityOn());
      SimTK::State s = p.state();
      p.tree().gravity->setMagnitude(s, p.tree().gravity->getDefaultMagnitude());
      p.tree().system.realize(s, SimTK::Stage::Dynamics);
      SimTK::Vector residual, none;  // c - f at zero acceleration, Simbody's u order
      p.tree().matter.calcResidualForceIgnoringConstraints(s, p.tree().system.getMobilityForces(s, SimTK::Stage::Dynamics),
                                                           p.tree().system.getRigidBodyForces(s, SimTK::Stage::Dynamics), none, residual);
      const MatX T = sim::StateMap(m, p.tree()).velocityMap(qs, s);
      const VecX simbody = -(T.transpose() * Eigen::Map<const VecX>(&residual[0], residual.size()));
      test::keepWorst(worst, (mine - simbody).norm() / simbody.norm());
      scale = std::max(scale, p.totalContactForce().z());
      for (const Vec6& w : p.forceSensorWrenches()) plates = std::max(plates, w.head<3>().norm());
    }
    EXPECT_LT(worst, 1e-11) << "variant " << variant;
    EXPECT_GT(scale, 100.0) << "variant " << variant << ": the contacts must carry the robot";
    EXPECT_GT(plates, 50.0) << "variant " << variant << ": the palms must load their wrists' sensors";
  }
}

TEST(Plant, AStepStartedFromTheSensedDynamicsEqualsAFreshOne) {
  expectSensedStartEqualsFresh(*sim::Robot::load(test::dmcJaxonSide()));
}

TEST(Plant, AStepStartedFromTheSensedDynamicsEqualsAFreshOneOnTalos) {
  DMC_REQUIRE_TALOS();
  expectSensedStartEqualsFresh(*sim::Robot::load(test::talosSide()));
}

/// The plant's tree with its fixed links merged (the default) has dmc's bodies and dmc's dynamics: one
/// Simbody body per dmc body, its mass matrix T^T M T equal to dmc's CRBA, and at random states the same
/// accelerations as the tree with a welded body per fixed link. TALOS has 27 fixed joints, rotated and
/// nested (links on links), which dmc_jaxon's three lack.
void expectTheMergedTreeHasTheModelsDynamics(const sim::Robot& robot) {
  const Model& m = robot.model;
  std::mt19937_64 rng(17);
  sim::SceneParams merged = test::emptyScene(), welded = test::emptyScene();
  welded.mergeFixedLinks = false;
  sim::Plant a(m, robot.urdf, merged, 5e-4, false), b(m, robot.urdf, welded, 5e-4, false);
  EXPECT_EQ(a.tree().matter.getNumBodies(), m.nbodies + 1);  // with Ground
  EXPECT_GT(b.tree().matter.getNumBodies(), a.tree().matter.getNumBodies());
  Data d(m);
  for (int k = 0; k < 5; ++k) {
    const VecX q = randomConfiguration(m, rng), v = test::randomVector(m.nv, rng, 0.5);
    a.setState(q, v);
    b.setState(q, v);
    crba(m, d, q);
    EXPECT_LT((test::simbodyMassMatrixInDmc(a, m, q) - d.M).norm(), 1e-10 * d.M.norm()) << "sample " << k;
    const SimTK::Vector& ua = a.udot();
    const VecX udotA = Eigen::Map<const VecX>(&ua[0], ua.size());
    const SimTK::Vector& ub = b.udot();
    const VecX udotB = Eigen::Map<const VecX>(&ub[0], ub.size());
    EXPECT_LT((udotA - udotB).norm(), 1e-9 * (1.0 + udotB.norm())) << "sample " << k;
  }
}

TEST(Plant, TheMergedTreeHasTheModelsDynamics) {
  expectTheMergedTreeHasTheModelsDynamics(*sim::Robot::load(test::dmcJaxonSide()));
}

TEST(Plant, TheMergedTreeHasTheModelsDynamicsOnTalos) {
  DMC_REQUIRE_TALOS();
  expectTheMergedTreeHasTheModelsDynamics(*sim::Robot::load(test::talosSide()));
}

// The contact-implicit Euler step (sim/plant_implicit.cpp) against its definition built here from
// Simbody alone: u1 = u0 + h (A + h K)^-1 A udot, with A = Simbody's mass matrix plus the rotor
// inertias, K = sum over touching pairs of J^T D J from Simbody's station Jacobians in its own u, and
// udot the explicit accelerations -- on the table, sliding and sticking, with random rates and torques.
TEST(Plant, TheContactImplicitEulerStepIsItsDefinition) {
  const auto loaded = sim::Robot::load(test::dmcJaxonSide());
  const sim::Robot& robot = *loaded;
  const Model& m = robot.model;
  std::mt19937_64 rng(11);
  sim::SceneParams scene;
  scene.integrator = sim::Integrator::LinearlyImplicitEuler;
  const double h = 5e-4;
  sim::Plant p(m, robot.urdf, scene, h, true);
  const SimTK::SimbodyMatterSubsystem& matter = p.tree().matter;
  double implicitEffect = 0.0;
  // Settled on the table first (joints locked), then random rates and torques from there.
  p.setState(sim::sittingConfiguration(m, scene.table), VecX::Zero(m.nv));
  p.lockJoints(true);
  for (int i = 0; i < 400; ++i) p.advance();
  p.lockJoints(false);
  VecX qSettled, vSettled;
  p.getState(qSettled, vSettled);
  for (int k = 0; k < 5; ++k) {
    p.setState(qSettled, test::randomVector(m.nv, rng, 0.05 * (k + 1)));
    p.setJointTorques(test::randomVector(m.numActuated(), rng, 30.0));
    const SimTK::Vector udot = p.udot();
    const SimTK::State& s = p.state();
    const int nu = s.getNU();
    std::vector<sim::SiteContact> pairs;
    p.analyticContact()->evaluate(s, pairs);
    MatX K = MatX::Zero(nu, nu), A = MatX::Zero(nu, nu);
    int touching = 0;
    for (const sim::SiteContact& c : pairs) {
      const sim::ContactSite& site = p.analyticContact()->sites()[static_cast<std::size_t>(c.site)];
      if (c.other >= 0 || site.kind != sim::ContactSite::Robot) continue;
      const SimTK::MobilizedBody& b = matter.getMobilizedBody(site.body);
      SimTK::Matrix JS;
      matter.calcStationJacobian(s, site.body, b.findStationAtGroundPoint(s, sim::toSim(c.point)), JS);
      MatX J(3, nu);
      for (int r = 0; r < 3; ++r)
        for (int i = 0; i < nu; ++i) J(r, i) = JS(r, i);
      K += J.transpose() * c.damping * J;
      ++touching;
    }
    ASSERT_GT(touching, 4);
    SimTK::Matrix M;
    matter.calcM(s, M);
    for (int r = 0; r < nu; ++r)
      for (int i = 0; i < nu; ++i) A(r, i) = M(r, i) + (r == i ? p.armature()[r] : 0.0);
    VecX ud(nu), u0(nu);
    for (int i = 0; i < nu; ++i) { ud[i] = udot[i]; u0[i] = s.getU()[i]; }
    const VecX x = (A + h * K).lu().solve(A * ud);
    test::keepWorst(implicitEffect, (x - ud).norm() / ud.norm());
    p.advance();
    VecX u1(nu);
    for (int i = 0; i < nu; ++i) u1[i] = p.state().getU()[i];
    const VecX expected = u0 + h * x;
    EXPECT_LT((u1 - expected).norm(), 1e-9 * (u1 - u0).norm()) << "case " << k;
  }
  EXPECT_GT(implicitEffect, 0.05);  // the contacts' damping matters at this step
}

// The push's impulse, exactly (Kutta's third-order method: the locked body's rotation enters the centre
// of mass's velocity at first order under Euler's).
TEST(Plant, APushChangesTheMomentumByItsImpulse) {
  const Model& m = test::dmcJaxon();
  sim::SceneParams scene = test::emptyScene();
  scene.integrator = sim::Integrator::Kutta3;
  sim::Disturbance d;
  d.link = "CHEST_LINK2";
  d.point = Vec3(0.1, 0.05, 0.2);
  d.force = Vec3(-150.0, 40.0, 20.0);
  d.start = 0.02;
  d.duration = 0.1;
  scene.disturbances.push_back(d);
  sim::Plant p(m, test::dmcJaxonUrdf(), scene, 5e-4);
  VecX q = neutral(m);
  q[2] = 10.0;
  p.setState(q, VecX::Zero(m.nv));
  p.lockJoints(true);
  Vec3 pushSeen = Vec3::Zero();
  for (int k = 0; k < 400; ++k) {  // 0.2 s: before, during and after the push
    p.advance();
    if (k == 100) pushSeen = p.disturbanceForce();
  }
  VecX q1, v1;
  p.getState(q1, v1);
  Data dd(m);
  centerOfMass(m, dd, q1, v1);
  const Vec3 vcom = dd.vcom;
  const double M = m.totalMass(), t = p.time();
  const Vec3 expected = (d.force * d.duration + M * m.gravity * t) / M;
  EXPECT_LT((vcom - expected).norm(), 1e-9);
  EXPECT_EQ(pushSeen, d.force);
  EXPECT_EQ(p.disturbanceForce(), Vec3::Zero());
  EXPECT_GT(v1.segment<3>(3).norm(), 0.05);  // off the centre of mass: it also spins the body
}

// A push named by a link the plant's tree merges into its body (a fixed joint's child) acts at its point
// in that link's frame: the same motion as the push named by the body at the point moved by the link's
// placement in it (the model's, not the tree's).
TEST(Plant, APushOnAMergedLinkActsAtItsPointInThatLink) {
  const Model& m = test::dmcJaxon();
  const SE3& X = m.frames[m.frameId("RARM_HAND")].placement;
  ASSERT_GT(X.p.norm(), 0.01);  // the hand's frame is not the wrist body's
  VecX state[3];
  for (int k = 0; k < 3; ++k) {  // by the link, by the body, by the link on a tree of welded links
    sim::SceneParams scene = test::emptyScene();
    scene.mergeFixedLinks = k < 2;
    sim::Disturbance d;
    d.link = k == 1 ? m.bodyNames[m.frames[m.frameId("RARM_HAND")].body] : "RARM_HAND";
    d.point = k == 1 ? X.act(Vec3(0.03, -0.02, 0.05)) : Vec3(0.03, -0.02, 0.05);
    d.force = Vec3(20.0, -30.0, 10.0);
    d.duration = 0.05;
    scene.disturbances.push_back(d);
    sim::Plant p(m, test::dmcJaxonUrdf(), scene, 5e-4);
    VecX q = neutral(m), v;
    q[2] = 10.0;
    p.setState(q, VecX::Zero(m.nv));
    for (int i = 0; i < 100; ++i) p.advance();
    p.getState(q, v);
    state[k] = v;
  }
  EXPECT_GT(state[0].tail(m.nv - 6).norm(), 0.1);  // the push moves the arm's joints
  EXPECT_LT((state[0] - state[1]).norm(), 1e-9 * state[0].norm());
  EXPECT_LT((state[0] - state[2]).norm(), 1e-9 * state[0].norm());
}

TEST(Plant, APendulumSwingsWithItsAnalyticPeriodAfterItsRelease) {
  const Model& m = test::dmcJaxon();
  sim::SceneParams scene = test::emptyScene();
  sim::PendulumParams pp;
  pp.pivot = Vec3(3.0, 0.0, 5.0);  // far from the robot
  pp.length = 1.2;
  pp.radius = 0.08;
  pp.mass = 15.0;
  pp.releaseAngle = 0.05;  // small: the linear period holds to 0.02 %
  pp.releaseTime = 0.1;
  scene.pendulums.push_back(pp);
  sim::Plant p(m, test::dmcJaxonUrdf(), scene, 2e-3);
  VecX q = neutral(m);
  q[2] = 10.0;
  p.setState(q, VecX::Zero(m.nv));
  const Vec3 x0 = p.pendulumPosition(0);
  EXPECT_NEAR(x0.x(), pp.pivot.x() - pp.length * std::sin(pp.releaseAngle), 1e-12);  // about +y: swings to -x
  EXPECT_NEAR(x0.z(), pp.pivot.z() - pp.length * std::cos(pp.releaseAngle), 1e-12);
  for (int k = 0; k < 25; ++k) p.advance();
  EXPECT_LT((p.pendulumPosition(0) - x0).norm(), 1e-12);  // held until its release
  const double g = 9.80665, I = 0.4 * pp.mass * pp.radius * pp.radius + pp.mass * pp.length * pp.length;
  const double period = 2 * M_PI * std::sqrt(I / (pp.mass * g * pp.length));
  std::vector<double> crossings;
  double prev = p.pendulumPosition(0).x() - pp.pivot.x(), tprev = p.time();
  while (p.time() < pp.releaseTime + 3.2 * period) {
    p.advance();
    const double x = p.pendulumPosition(0).x() - pp.pivot.x();
    if ((prev < 0) != (x < 0)) crossings.push_back(tprev + (p.time() - tprev) * prev / (prev - x));
    prev = x;
    tprev = p.time();
  }
  ASSERT_GE(crossings.size(), 6u);
  const double measured = (crossings[5] - crossings[1]) / 2.0;
  EXPECT_NEAR(measured, period, 5e-4 * period);
}
