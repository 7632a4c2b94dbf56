// The contact-wrench estimator (eqs. 9-12) recovers wrenches injected into exact dynamics, static and
// moving, stays within its constraints on noisy data, and its offset absorbs a model error.
#include "test_support.hpp"

#include <dmc/compliance_control.hpp>
#include <dmc/contact_wrench_estimator.hpp>

#include "sitting_fixture.hpp"

#include <Eigen/Cholesky>
#include <Eigen/QR>

#include <cstdio>

using namespace dmc;

namespace {

struct EstimatorSetup {
  std::vector<EstimatedContact> est;
  std::vector<Index> sensors;
};

EstimatorSetup thighsAndHands(const Model& m) {
  EstimatorSetup s;
  for (const char* c : {"rleg_thigh_back", "lleg_thigh_back"}) {
    const ContactSurface& cs = m.contacts[m.contactId(c)];
    s.est.push_back({cs.frame, cs.size_x, cs.size_y, 0.8, 5000.0});
  }
  for (const char* f : {"rhsensor", "lhsensor"})
    for (const auto& fs : m.forceSensors)
      if (fs.name == f) s.sensors.push_back(fs.frame);
  return s;
}

/// Wrenches inside the estimator's constraints (fz > 0, CoP inside, friction).
Vec6 plausibleWrench(std::mt19937_64& rng, double fz, double tangential = 0.2) {
  std::uniform_real_distribution<double> U(-1, 1);
  Vec6 w;
  const double s = tangential / 0.2;  // moments (CoP offsets) scale with the tangential share
  // Centre of pressure inside the thigh's contact rectangle (1 cm either side across it, 17 cm along it).
  w << tangential * fz * U(rng), tangential * fz * U(rng), fz, s * 0.008 * fz * U(rng), s * 0.05 * fz * U(rng),
      s * 0.005 * fz * U(rng);
  return w;
}

/// Forward dynamics of the exact model: M qdd = tau + J^T w - (C v + g), with the wrenches on frames.
VecX forwardDynamics(const Model& m, const VecX& q, const VecX& v, const VecX& tau, const std::vector<FrameWrench>& w) {
  Data d(m);
  const VecX bias = rnea(m, d, q, v, VecX::Zero(m.nv), w);  // C v + g - J^T w
  const MatX M = MatX(crba(m, d, q).selfadjointView<Eigen::Upper>());
  return M.llt().solve(tau - bias);
}
}  // namespace

TEST(ContactWrenchEstimator, RecoversInjectedWrenchesStaticAndMoving) {
  const Model& m = test::dmcJaxon();
  const EstimatorSetup s = thighsAndHands(m);
  std::mt19937_64 rng(4);
  for (int movingCase = 0; movingCase < 2; ++movingCase) {
    ContactWrenchEstimatorConfig c;
    c.coriolis = movingCase == 1;
    c.forceRegularization = c.momentRegularization = 1e-13;  // exact data: only the weak mode needs it
    ContactWrenchEstimator est(m, s.est, s.sensors, c);
    double worst = 0.0, worstFull = 0.0;
    for (int trial = 0; trial < 20; ++trial) {
      const VecX q = randomConfiguration(m, rng);
      const VecX v = movingCase ? test::randomVector(m.nv, rng, 0.5) : VecX::Zero(m.nv);
      VecX tau = VecX::Zero(m.nv);
      tau.tail(m.numActuated()) = test::randomVector(m.numActuated(), rng, 20.0);
      std::vector<Vec6> truth{plausibleWrench(rng, 400), plausibleWrench(rng, 300)};
      std::vector<Vec6> sensed{test::randomVector(6, rng, 30.0), test::randomVector(6, rng, 30.0)};
      std::vector<FrameWrench> all;
      for (int k = 0; k < 2; ++k) all.push_back({s.est[k].frame, Force(truth[k].head<3>(), truth[k].tail<3>()), ReferenceFrame::Local});
      for (int k = 0; k < 2; ++k) all.push_back({s.sensors[k], Force(sensed[k].head<3>(), sensed[k].tail<3>()), ReferenceFrame::Local});
      const VecX qdd = forwardDynamics(m, q, v, tau, all);
      const bool active[2] = {true, true};
      Vec6 out[2];
      ASSERT_EQ(est.estimate(q, v, qdd, tau, sensed.data(), active, out), QpStatus::Optimal);
      for (int k = 0; k < 2; ++k) {
        test::keepWorst(worst, std::abs(out[k][2] - truth[k][2]) / truth[k][2]);
        test::keepWorst(worstFull, (out[k] - truth[k]).norm() / truth[k].norm());
      }
    }
    // Exact data: recovered up to what the regularization takes from the weak mode (see the header).
    EXPECT_LT(worst, 5e-4) << (movingCase ? "moving" : "static");
    EXPECT_LT(worstFull, 5e-4) << (movingCase ? "moving" : "static");
    std::printf("%s: worst normal-force error %.2g, worst full-wrench error %.2g (relative)\n",
                movingCase ? "moving" : "static", worst, worstFull);
    RecordProperty(movingCase ? "moving_worst_fz_rel" : "static_worst_fz_rel", std::to_string(worst));
  }
}

TEST(ContactWrenchEstimator, WithoutCoriolisTheMovingErrorIsMeasuredAndBounded) {
  // The paper's choice (no Coriolis) against the same estimator with it, on the same moving states: the
  // difference is the neglected term's (the regularization's bias is in both), so the flag must reach the
  // estimate and the term must matter at 0.3 rad/s, yet stay a fraction of the weight.
  const Model& m = test::dmcJaxon();
  const EstimatorSetup s = thighsAndHands(m);
  ContactWrenchEstimatorConfig c;
  c.forceRegularization = c.momentRegularization = 1e-11;
  ContactWrenchEstimatorConfig withCoriolis = c;
  withCoriolis.coriolis = true;
  ContactWrenchEstimator est(m, s.est, s.sensors, c), full(m, s.est, s.sensors, withCoriolis);
  std::mt19937_64 rng(8);
  double worst = 0.0, sq = 0.0, sqFull = 0.0;
  for (int trial = 0; trial < 20; ++trial) {
    const VecX q = randomConfiguration(m, rng);
    const VecX v = test::randomVector(m.nv, rng, 0.3);  // brisk whole-body motion: 0.3 rad/s per joint
    VecX tau = VecX::Zero(m.nv);
    tau.tail(m.numActuated()) = test::randomVector(m.numActuated(), rng, 20.0);
    std::vector<Vec6> truth{plausibleWrench(rng, 400), plausibleWrench(rng, 300)};
    std::vector<Vec6> sensed{Vec6::Zero(), Vec6::Zero()};
    std::vector<FrameWrench> all;
    for (int k = 0; k < 2; ++k) all.push_back({s.est[k].frame, Force(truth[k].head<3>(), truth[k].tail<3>()), ReferenceFrame::Local});
    const VecX qdd = forwardDynamics(m, q, v, tau, all);
    const bool active[2] = {true, true};
    Vec6 out[2], outFull[2];
    ASSERT_EQ(est.estimate(q, v, qdd, tau, sensed.data(), active, out), QpStatus::Optimal);
    ASSERT_EQ(full.estimate(q, v, qdd, tau, sensed.data(), active, outFull), QpStatus::Optimal);
    for (int k = 0; k < 2; ++k) {
      test::keepWorst(worst, std::abs(out[k][2] - truth[k][2]));
      sq += std::pow(out[k][2] - truth[k][2], 2);
      sqFull += std::pow(outFull[k][2] - truth[k][2], 2);
    }
  }
  // The neglected term, not the regularization or the cone (where a truth sits on its edge, both
  // estimators' errors grow), makes the error: RMS over the 40 forces.
  EXPECT_GT(std::sqrt(sq), 10 * std::sqrt(sqFull));
  EXPECT_GT(worst, 1.0);
  EXPECT_LT(worst, 0.1 * 1200);  // a measurement: under 10 % of the weight at 0.3 rad/s on every coordinate
  RecordProperty("no_coriolis_worst_fz_error_N", std::to_string(worst));
  RecordProperty("rms_fz_error_N_without_with_coriolis", std::to_string(std::sqrt(sq / 40)) + " " + std::to_string(std::sqrt(sqFull / 40)));
}

TEST(ContactWrenchEstimator, APriorKeepsThePlannedSplitWhereTheDynamicsCannotTell) {
  const Model& m = test::dmcJaxon();
  const EstimatorSetup s = thighsAndHands(m);
  ContactWrenchEstimator plain(m, s.est, s.sensors), withPrior(m, s.est, s.sensors);  // default regularization
  std::mt19937_64 rng(6);
  double errPlain = 0, errPrior = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const VecX q = randomConfiguration(m, rng);
    VecX tau = VecX::Zero(m.nv);
    tau.tail(m.numActuated()) = test::randomVector(m.numActuated(), rng, 20.0);
    // Sitting-like loads: mostly normal, small tangential forces and CoP offsets the plan does not know.
    std::vector<Vec6> truth{plausibleWrench(rng, 400, 0.02), plausibleWrench(rng, 300, 0.02)};
    std::vector<FrameWrench> all;
    for (int k = 0; k < 2; ++k) all.push_back({s.est[k].frame, Force(truth[k].head<3>(), truth[k].tail<3>()), ReferenceFrame::Local});
    const VecX qdd = forwardDynamics(m, q, VecX::Zero(m.nv), tau, all);
    for (int k = 0; k < 2; ++k) {  // a plan that is right about the normal forces only
      Vec6 plan = Vec6::Zero();
      plan[2] = truth[k][2];
      withPrior.setPrior(k, plan);
    }
    const std::vector<Vec6> sensed{Vec6::Zero(), Vec6::Zero()};
    const bool active[2] = {true, true};
    Vec6 a[2], b[2];
    ASSERT_EQ(plain.estimate(q, VecX::Zero(m.nv), qdd, tau, sensed.data(), active, a), QpStatus::Optimal);
    ASSERT_EQ(withPrior.estimate(q, VecX::Zero(m.nv), qdd, tau, sensed.data(), active, b), QpStatus::Optimal);
    for (int k = 0; k < 2; ++k) {
      test::keepWorst(errPlain, std::abs(a[k][2] - truth[k][2]));
      test::keepWorst(errPrior, std::abs(b[k][2] - truth[k][2]));
    }
  }
  EXPECT_LT(errPrior, 0.5 * errPlain);
  RecordProperty("fz_error_zero_prior_N", std::to_string(errPlain));
  RecordProperty("fz_error_plan_prior_N", std::to_string(errPrior));
  std::printf("default regularization: worst fz error %.1f N towards zero, %.1f N towards the plan\n", errPlain, errPrior);
}

TEST(ContactWrenchEstimator, StaysInsideItsConstraintsOnNoisyData) {
  const Model& m = test::dmcJaxon();
  const EstimatorSetup s = thighsAndHands(m);
  ContactWrenchEstimator est(m, s.est, s.sensors);
  std::mt19937_64 rng(9);
  for (int trial = 0; trial < 50; ++trial) {
    const VecX q = randomConfiguration(m, rng);
    VecX tau = VecX::Zero(m.nv);
    tau.tail(m.numActuated()) = test::randomVector(m.numActuated(), rng, 20.0);
    std::vector<Vec6> truth{plausibleWrench(rng, 400), plausibleWrench(rng, 300)};
    std::vector<FrameWrench> all;
    for (int k = 0; k < 2; ++k) all.push_back({s.est[k].frame, Force(truth[k].head<3>(), truth[k].tail<3>()), ReferenceFrame::Local});
    VecX qdd = forwardDynamics(m, q, VecX::Zero(m.nv), tau, all);
    qdd += test::randomVector(m.nv, rng, 0.5);                  // noisy accelerations
    tau.tail(m.numActuated()) += test::randomVector(m.numActuated(), rng, 5.0);  // friction-like torque errors
    std::vector<Vec6> sensed{test::randomVector(6, rng, 2.0), test::randomVector(6, rng, 2.0)};
    const bool active[2] = {true, trial % 3 != 0};  // sometimes only one contact is in the plan
    Vec6 out[2];
    ASSERT_EQ(est.estimate(q, VecX::Zero(m.nv), qdd, tau, sensed.data(), active, out), QpStatus::Optimal);
    for (int k = 0; k < 2; ++k) {
      if (!active[k]) { EXPECT_EQ(out[k], Vec6::Zero()); continue; }
      const Vec6& w = out[k];
      const double tol = 1e-6 * (1 + w.norm());
      EXPECT_GE(w[2], -tol);
      EXPECT_LE(std::abs(w[0]), 0.8 * w[2] + tol);
      EXPECT_LE(std::abs(w[1]), 0.8 * w[2] + tol);
      EXPECT_LE(std::abs(w[3]), 0.5 * s.est[k].sizeY * w[2] + tol);
      EXPECT_LE(std::abs(w[4]), 0.5 * s.est[k].sizeX * w[2] + tol);
    }
  }
}

TEST(ContactWrenchEstimator, TheOffsetAbsorbsAModelErrorCalibratedWhileFree) {
  const Model& m = test::dmcJaxon();
  const EstimatorSetup s = thighsAndHands(m);
  // The "real robot": 3 kg more in the chest than the model knows.
  Model real = m;
  const Index chest = m.bodyId("CHEST_LINK2");
  real.inertia[chest] = Inertia(real.inertia[chest].mass + 3.0, real.inertia[chest].com, real.inertia[chest].Ic);
  std::mt19937_64 rng(12);
  const VecX q = randomConfiguration(m, rng), zero = VecX::Zero(m.nv);
  Data d(real);
  computeJointJacobians(real, d, q);
  MatX Js = MatX::Zero(m.nv, 12);  // J_sen^T of both hand sensors
  Mat6X J(6, m.nv);
  for (int k = 0; k < 2; ++k) {
    getFrameJacobian(real, d, s.sensors[k], ReferenceFrame::Local, J);
    Js.middleCols(6 * k, 6) = J.transpose();
  }
  // A static real robot held by its hands (sensed) with the given thigh loads: the hands take what the root
  // rows need (minimum norm), the joints the rest.
  auto holdStatic = [&](const std::vector<FrameWrench>& thighs, std::vector<Vec6>& sensed, VecX& tau) {
    const VecX gr = rnea(real, d, q, zero, zero, thighs);  // g - J_est^T w_est
    const VecX ws = Js.topRows(6).completeOrthogonalDecomposition().solve(gr.head<6>());
    sensed = {ws.head<6>(), ws.tail<6>()};
    tau = gr - Js * ws;
    ASSERT_LT(tau.head<6>().norm(), 1e-9);
  };
  std::vector<Vec6> sensed;
  VecX tau;
  holdStatic({}, sensed, tau);
  ContactWrenchEstimatorConfig c;
  c.forceRegularization = c.momentRegularization = 1e-13;
  ContactWrenchEstimator est(m, s.est, s.sensors, c);
  for (int k = 0; k < 10; ++k) est.addOffsetSample(q, zero, zero, tau, sensed.data());  // thighs free
  est.finishOffsetCalibration();
  // Then the thighs touch down at the same posture.
  std::vector<Vec6> truth{plausibleWrench(rng, 400), plausibleWrench(rng, 300)};
  std::vector<FrameWrench> all;
  for (int k = 0; k < 2; ++k) all.push_back({s.est[k].frame, Force(truth[k].head<3>(), truth[k].tail<3>()), ReferenceFrame::Local});
  holdStatic(all, sensed, tau);
  const bool active[2] = {true, true};
  Vec6 out[2];
  ASSERT_EQ(est.estimate(q, zero, zero, tau, sensed.data(), active, out), QpStatus::Optimal);
  double withOffset = 0.0;
  for (int k = 0; k < 2; ++k) test::keepWorst(withOffset, std::abs(out[k][2] - truth[k][2]));
  est.setOffset(VecX::Zero(m.nv));
  ASSERT_EQ(est.estimate(q, zero, zero, tau, sensed.data(), active, out), QpStatus::Optimal);
  double without = 0.0;
  for (int k = 0; k < 2; ++k) test::keepWorst(without, std::abs(out[k][2] - truth[k][2]));
  EXPECT_LT(withOffset, 0.1);
  EXPECT_GT(without, 10 * withOffset);
  RecordProperty("fz_error_with_offset_N", std::to_string(withOffset));
  RecordProperty("fz_error_without_offset_N", std::to_string(without));
}

TEST(EndEffectorOffset, MovesTheHandByTheDisplacementToFirstOrder) {
  const Model& m = test::dmcJaxon();
  std::mt19937_64 rng(2);
  const Index hand = m.contacts[m.contactId("larm_palm")].frame;
  EndEffectorOffset ik(m, hand);
  Data d(m);
  for (int trial = 0; trial < 10; ++trial) {
    VecX q = randomConfiguration(m, rng);
    forwardKinematics(m, d, q);
    const Vec3 p0 = updateFramePlacement(m, d, hand).p;
    const Vec3 dx(0.004, -0.003, 0.005);
    const VecX before = q;
    ik.apply(q, dx);
    forwardKinematics(m, d, q);
    const Vec3 p1 = updateFramePlacement(m, d, hand).p;
    EXPECT_LT((p1 - p0 - dx).norm(), 0.1 * dx.norm()) << trial;  // first order (and damped near singularity)
    EXPECT_EQ(q.head(7), before.head(7));                          // the root stays
    EXPECT_EQ(q[m.idxQ[m.jointId("RARM_JOINT3")]], before[m.idxQ[m.jointId("RARM_JOINT3")]]);  // other arm too
  }
}

TEST(OnlineSystem, OnAPerfectStaticRobotEverythingAgreesWithThePlan) {
  const Model& m = test::dmcJaxon();
  const PlanSample plan = staticPlan(m, test::sittingLikeConfiguration(m), test::sittingContacts());
  const Measurement meas = test::perfectMeasurement(m, plan);
  OnlineSystemConfig c;
  OnlineSystem sys(m, c);
  sys.reset(plan.q);
  const std::vector<JointCommand>* cmd = nullptr;
  for (int k = 0; k < 20; ++k) cmd = &sys.step(plan, meas);
  const OnlineSystemLog& L = sys.log();
  ASSERT_EQ(L.estimation, QpStatus::Optimal);
  ASSERT_EQ(L.distribution, DistributionStatus::Optimal);
  const double weight = m.totalMass() * 9.80665;
  for (const auto& name : test::sittingContacts()) {
    const Index k = m.contactId(name);
    EXPECT_NEAR(L.measured[k][2], plan.contacts[k].wrench[2], 1e-3 * weight) << name;  // sensed and estimated
    EXPECT_NEAR(L.distributed[k][2], plan.contacts[k].wrench[2], 1e-6 * weight) << name;
  }
  ASSERT_TRUE(L.zmpValid);
  EXPECT_LT((L.zmpMeas - L.zmpRef).norm(), 1e-4);
  EXPECT_LT((L.zmpModified - L.zmpRef).norm(), 1e-4);  // nothing to correct
  EXPECT_LT((L.qEstimate - plan.q).norm(), 1e-9);
  // The torques of eq. 6 are those that hold the robot: what the perfect robot measures. One command per
  // actuated joint (an empty command list would pass the loop below vacuously).
  ASSERT_NE(cmd, nullptr);
  ASSERT_EQ(cmd->size(), static_cast<std::size_t>(m.numActuated()));
  ASSERT_EQ(meas.tau.size(), m.numActuated());
  for (std::size_t j = 0; j < cmd->size(); ++j) EXPECT_NEAR((*cmd)[j].tauRef, meas.tau[static_cast<Eigen::Index>(j)], 1e-6);
}

// shareTheWeight: equal shares, a capped contact at its cap, the rest shared by the others -- also when a
// contact is only found over its share once another's cap has raised it -- and the caps when all bind.
TEST(StaticPlan, ShareTheWeightCapsAndSharesTheRest) {
  auto shares = [](double weight, std::vector<double> caps) {
    std::vector<DistributionContact> dc(caps.size());
    for (std::size_t i = 0; i < caps.size(); ++i) dc[i].fzMax = caps[i];
    shareTheWeight(weight, dc);
    std::vector<double> out;
    for (const auto& c : dc) out.push_back(c.reference[2]);
    return out;
  };
  EXPECT_EQ(shares(90.0, {1e9, 1e9, 1e9}), (std::vector<double>{30.0, 30.0, 30.0}));
  EXPECT_EQ(shares(100.0, {34.0, 30.0, 1e9}), (std::vector<double>{34.0, 30.0, 36.0}));
  EXPECT_EQ(shares(100.0, {26.0, 1e9, 20.0, 1e9}), (std::vector<double>{26.0, 27.0, 20.0, 27.0}));  // 26 binds only once 20 has
  EXPECT_EQ(shares(100.0, {10.0, 20.0}), (std::vector<double>{10.0, 20.0}));  // all capped: the caps (staticPlan throws)
}

// A contact's max_normal_force caps every distribution of its load: the static plan gives the capped palms
// no more than the cap and still balances the weight on the others, and OnlineSystem's distribution keeps
// the cap even against a plan (here the uncapped one) that asks for more.
TEST(OnlineSystem, AContactsMaxNormalForceCapsThePlanAndTheDistribution) {
  Model m = test::dmcJaxon();
  const VecX q = test::sittingLikeConfiguration(m);
  const PlanSample uncapped = staticPlan(m, q, test::sittingContacts());
  const double weight = m.totalMass() * 9.80665, cap = 0.05 * weight;
  const Index r = m.contactId("rarm_palm"), l = m.contactId("larm_palm");
  ASSERT_GT(uncapped.contacts[r].wrench[2], 2 * cap);  // the cap binds
  m.contacts[r].maxNormalForce = m.contacts[l].maxNormalForce = cap;
  const PlanSample plan = staticPlan(m, q, test::sittingContacts());
  double sum = 0.0;
  for (const auto& name : test::sittingContacts()) sum += plan.contacts[m.contactId(name)].wrench[2];
  EXPECT_LE(plan.contacts[r].wrench[2], cap * (1 + 1e-9));
  EXPECT_LE(plan.contacts[l].wrench[2], cap * (1 + 1e-9));
  EXPECT_NEAR(sum, weight, 1e-6 * weight);  // the level palms' f_z is world z
  OnlineSystem sys(m, OnlineSystemConfig{});
  sys.reset(uncapped.q);
  const Measurement meas = test::perfectMeasurement(m, uncapped);
  for (int k = 0; k < 5; ++k) sys.step(uncapped, meas);
  EXPECT_LE(sys.log().distributed[r][2], cap * (1 + 1e-9));
  EXPECT_LE(sys.log().distributed[l][2], cap * (1 + 1e-9));
  EXPECT_GT(sys.log().distributed[r][2], 0.5 * cap);  // capped, not dropped
  for (auto& c : m.contacts) c.maxNormalForce = cap;  // four contacts cannot carry the weight: a clear error
  EXPECT_THROW(staticPlan(m, q, test::sittingContacts()), ConfigError);
}

// The model-error estimate (ComOffsetConfig): a robot resting 0.05 rad off its plan at the chest (what
// encoder offsets or mass errors leave) cannot move its CoM to where the plan has it. Without the estimate
// the stabilizer holds the modified ZMP about (1 + k1 + k3) times the CoM error away from the measured ZMP
// for good; with it the two meet within a few time constants, and the estimate is the CoM error.
TEST(OnlineSystem, TheComOffsetEstimateBringsTheModifiedZmpOntoTheMeasuredOneAtRest) {
  const Model& m = test::dmcJaxon();
  const VecX q = test::sittingLikeConfiguration(m);
  VecX qWorld = q;
  qWorld[m.idxQ[m.jointId("CHEST_JOINT1")]] += 0.05;
  const PlanSample plan = staticPlan(m, q, test::sittingContacts());
  const Measurement meas = test::perfectMeasurement(m, staticPlan(m, qWorld, test::sittingContacts()));
  auto rest = [&](double rate, double seconds) {
    OnlineSystemConfig c;
    c.comOffset.rate = rate;
    OnlineSystem sys(m, c);
    sys.reset(plan.q);
    for (int k = 0; k < static_cast<int>(seconds / c.dt); ++k) sys.step(plan, meas);
    return sys.log();
  };
  const OnlineSystemLog off = rest(0.0, 4.0), on = rest(0.5, 10.0);
  ASSERT_TRUE(off.zmpValid && on.zmpValid);
  const Eigen::Vector2d comError = (off.com - off.comRef).head<2>();
  const double gapOff = (off.zmpModified - off.zmpMeas).head<2>().norm(), gapOn = (on.zmpModified - on.zmpMeas).head<2>().norm();
  EXPECT_GT(comError.norm(), 0.004);     // the chest's 0.05 rad moves the CoM by millimetres
  EXPECT_GT(gapOff, 0.3 * comError.norm());  // held off without the estimate
  EXPECT_LT(gapOn, 0.05 * gapOff);           // brought together with it (10 s = 5 time constants)
  EXPECT_LT((on.comOffset.head<2>() - (on.com - on.comRef).head<2>()).norm(), 0.05 * comError.norm());
  EXPECT_EQ(off.comOffset, Vec3::Zero());    // off: nothing estimated
}

// The differentiated gyro behind two first-order stages: on a perfect static robot whose gyro reads white
// noise, the thighs' estimated f_z scatters less than behind one stage by about the two filters' noise-gain
// ratio (the root sum of squares of each filter's impulse response on a first difference, computed
// independently below: 4.41 for two 15 Hz stages against one, session 18's; 2.29 for the default two
// 23.3 Hz stages against one 15 Hz stage, session 17's path), and its mean stays on the plan.
TEST(OnlineSystem, TwoStagesOnTheGyroDerivativeCutTheEstimatesNoise) {
  const Model& m = test::dmcJaxon();
  const PlanSample plan = staticPlan(m, test::sittingLikeConfiguration(m), test::sittingContacts());
  const Index thigh = m.contactId("rleg_thigh_back");
  auto scatter = [&](int stages, double cutoffHz, double& mean) {
    OnlineSystemConfig c;
    c.gyroDerivativeStages = stages;
    c.gyroDerivativeCutoffHz = cutoffHz;
    OnlineSystem sys(m, c);
    sys.reset(plan.q);
    Measurement meas = test::perfectMeasurement(m, plan);
    std::mt19937_64 rng(7);
    std::normal_distribution<double> noise(0.0, 0.002);  // rad/s, the scenarios' gyro noise
    double sum = 0, sum2 = 0;
    const int n = 3000, settle = 500;
    for (int k = 0; k < n; ++k) {
      for (int i = 0; i < 3; ++i) meas.gyro[i] = noise(rng);
      sys.step(plan, meas);
      if (k < settle) continue;
      const double fz = sys.log().measured[thigh][2];
      sum += fz;
      sum2 += fz * fz;
    }
    mean = sum / (n - settle);
    return std::sqrt(sum2 / (n - settle) - mean * mean);
  };
  auto noiseGain = [](int stages, double cutoffHz) {  // the filters on an impulse: sqrt(sum h_k^2)
    const double a = 1.0 - std::exp(-2.0 * M_PI * cutoffHz * 0.002);
    double y1 = 0, y2 = 0, prev = 0, s = 0;
    for (int k = 0; k < 2000; ++k) {
      const double w = k == 0 ? 1.0 : 0.0, diff = w - prev;
      prev = w;
      y1 += a * (diff - y1);
      y2 += a * (y1 - y2);
      s += stages == 2 ? y2 * y2 : y1 * y1;
    }
    return std::sqrt(s);
  };
  const double fc = OnlineSystemConfig{}.gyroDerivativeCutoffHz;
  ASSERT_EQ(OnlineSystemConfig{}.gyroDerivativeStages, 2);
  double mean1 = 0, mean2 = 0, mean15 = 0;
  const double sd1 = scatter(1, 15.0, mean1), sd2 = scatter(2, fc, mean2), sd15 = scatter(2, 15.0, mean15);
  const double expected = noiseGain(1, 15.0) / noiseGain(2, fc), expected15 = noiseGain(1, 15.0) / noiseGain(2, 15.0);
  EXPECT_NEAR(expected, 2.29, 0.01);  // the configured default's gain (4.41 for two 15 Hz stages)
  EXPECT_GT(sd1, 1.0);  // N: the gyro noise reaches the estimate at all
  EXPECT_NEAR(sd1 / sd2, expected, 0.25 * expected);
  EXPECT_NEAR(sd1 / sd15, expected15, 0.25 * expected15);
  EXPECT_NEAR(mean2, plan.contacts[thigh].wrench[2], 3.0 * sd2);
  RecordProperty("thigh_fz_sd_one_stage_N", std::to_string(sd1));
  RecordProperty("thigh_fz_sd_two_stages_N", std::to_string(sd2));
  RecordProperty("thigh_fz_sd_two_15Hz_stages_N", std::to_string(sd15));
}

TEST(OnlineSystem, NaNMeasurementsNeverReachTheCommandsAndTheSystemRecovers) {
  const Model& m = test::dmcJaxon();
  const PlanSample plan = staticPlan(m, test::sittingLikeConfiguration(m), test::sittingContacts());
  const Measurement good = test::perfectMeasurement(m, plan);
  OnlineSystem sys(m, OnlineSystemConfig{});
  sys.reset(plan.q);
  for (int k = 0; k < 10; ++k) sys.step(plan, good);
  Measurement bad = good;
  bad.q[3] = NAN;
  bad.dq[5] = NAN;
  bad.tau[7] = NAN;
  bad.forceSensors[2][2] = NAN;
  bad.gyro[1] = NAN;
  for (int k = 0; k < 5; ++k) {
    for (const auto& c : sys.step(plan, bad)) {
      EXPECT_TRUE(std::isfinite(c.qRef) && std::isfinite(c.dqRef) && std::isfinite(c.tauRef));
    }
    EXPECT_TRUE(sys.log().zmpModified.allFinite());
  }
  for (int k = 0; k < 10; ++k) sys.step(plan, good);
  EXPECT_EQ(sys.log().estimation, QpStatus::Optimal);
  EXPECT_TRUE(sys.log().qEstimate.allFinite());
  // Wrong sizes are refused.
  Measurement shortMeas = good;
  shortMeas.q.resize(3);
  EXPECT_THROW(sys.step(plan, shortMeas), std::invalid_argument);
}

// Contact detection on exact static data: the world has the left thigh loaded, the plan has it open.
// Without detection the online system believes the plan (no load there); with it, the thigh is detected
// after onSamples periods (6 ms <= 20 ms) and its load estimated; when the load goes, it is released after
// offSamples.
TEST(OnlineSystem, ContactDetectionFindsALoadedContactThePlanLeavesOpenAndReleasesIt) {
  const Model& m = test::dmcJaxon();
  const VecX q = test::sittingLikeConfiguration(m);
  const PlanSample world = staticPlan(m, q, test::sittingContacts());
  const std::vector<std::string> threeNames{"rarm_palm", "larm_palm", "rleg_thigh_back"};
  const PlanSample plan = staticPlan(m, q, threeNames);  // the plan (and the world after the load goes)
  const Measurement loaded = test::perfectMeasurement(m, world), unloaded = test::perfectMeasurement(m, plan);
  const Index left = m.contactId("lleg_thigh_back");
  const double trueFz = world.contacts[left].wrench[2], weight = m.totalMass() * 9.80665;
  ASSERT_GT(trueFz, 0.1 * weight);
  for (bool detect : {false, true}) {
    OnlineSystemConfig c;
    c.detection.enabled = detect;
    OnlineSystem sys(m, c);
    sys.reset(q);
    int firstDetected = -1;
    for (int k = 0; k < 20; ++k) {
      sys.step(plan, loaded);
      if (firstDetected < 0 && sys.log().detected[left]) firstDetected = k;
    }
    if (!detect) {
      EXPECT_EQ(firstDetected, -1);
      EXPECT_EQ(sys.log().measured[left][2], 0.0);
      continue;
    }
    // Step 0 seeds the states from the plan; each later step is one sample.
    EXPECT_EQ(firstDetected, c.detection.onSamples);
    EXPECT_LE(firstDetected * c.dt, 0.020);
    EXPECT_NEAR(sys.log().measured[left][2], trueFz, 0.01 * weight);
    int released = -1;
    for (int k = 0; k < 20; ++k) {
      sys.step(plan, unloaded);
      if (released < 0 && !sys.log().detected[left]) released = k + 1;
    }
    EXPECT_EQ(released, c.detection.offSamples);
    EXPECT_TRUE(sys.log().detected[m.contactId("rleg_thigh_back")]);  // the planned, loaded one stays
    EXPECT_NEAR(sys.log().measured[left][2], 0.0, 1e-9);
  }
}

// The detection's kinematic gate: a thigh that touched down, is open in the plan and was then lifted 2 cm
// (by the measured hip angle) is not detected however much load the estimator puts on it -- the phantom load
// of C's fast phases, made here by leaving the joint torques of the loaded world in the measurement. Both
// thighs are lifted: the other, still anchored, must not hide the lift (judged by its own anchor among four,
// the left thigh would see only 1 of its 2 cm). Without the gate (maxGap 0) the same phantom keeps it detected.
TEST(OnlineSystem, ContactDetectionIgnoresTheLoadOfAContactLiftedClearOfWhereItTouchedDown) {
  const Model& m = test::dmcJaxon();
  const VecX q = test::sittingLikeConfiguration(m);
  const PlanSample four = staticPlan(m, q, test::sittingContacts());
  const PlanSample three = staticPlan(m, q, {"rarm_palm", "larm_palm", "rleg_thigh_back"});
  const Measurement loaded = test::perfectMeasurement(m, four);
  const Index left = m.contactId("lleg_thigh_back");
  // Each hip pitched so that its thigh's contact frame rises 2 cm (the side that lifts it).
  Measurement lifted = loaded;
  for (const auto& [hip, thigh] : {std::pair<const char*, const char*>{"LLEG_JOINT2", "lleg_thigh_back"},
                                   std::pair<const char*, const char*>{"RLEG_JOINT2", "rleg_thigh_back"}}) {
    const Index iq = m.idxQ[m.jointId(hip)], frame = m.contacts[m.contactId(thigh)].frame;
    auto thighZ = [&](double dHip) {
      VecX qq = q;
      qq[iq] += dHip;
      Data d(m);
      forwardKinematics(m, d, qq);
      updateFramePlacements(m, d);
      return d.oMf[frame].p.z();
    };
    const double z0 = thighZ(0.0), dHip = 0.02 / ((thighZ(1e-4) - z0) / 1e-4);
    ASSERT_NEAR(thighZ(dHip) - z0, 0.02, 0.002) << thigh;
    lifted.q[iq - 7] += dHip;
  }
  for (double gap : {0.01, 0.0}) {
    OnlineSystemConfig c;
    c.detection.enabled = true;
    c.detection.maxGap = gap;
    OnlineSystem sys(m, c);
    sys.reset(q);
    for (int k = 0; k < 10; ++k) sys.step(four, loaded);
    ASSERT_TRUE(sys.log().detected[left]);
    ASSERT_TRUE(sys.odometry().touched(static_cast<std::size_t>(left)));
    for (int k = 0; k < 20; ++k) sys.step(three, lifted);
    if (gap > 0) {
      EXPECT_EQ(sys.log().detected[left], 0);  // released after offSamples, and not found again
    } else {
      EXPECT_GT(sys.log().measured[left][2], c.detection.onForce);  // the phantom the gate ignores
      EXPECT_EQ(sys.log().detected[left], 1);
    }
  }
}

namespace {
/// Runs f, which must throw ConfigError whose message holds every part.
template <class F>
void expectConfigError(F f, std::initializer_list<const char*> parts) {
  try {
    f();
    ADD_FAILURE() << "no ConfigError; expected " << *parts.begin();
  } catch (const ConfigError& e) {
    for (const char* p : parts) EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
  }
}
}  // namespace

// Every config struct checks itself: the first bad field is named with its rule, unit and value, and the
// algorithms' constructors refuse a bad config.
TEST(Configs, CheckNamesTheBadFieldItsUnitAndValue) {
  const Model& m = test::dmcJaxon();
  expectConfigError([] { LipmStabilizerConfig c; c.dt = -1; LipmStabilizer s(c); },
                    {"LipmStabilizerConfig.dt: must be > 0 s, got -1"});
  expectConfigError([] { LipmStabilizerConfig c; c.supportMargin = -0.5; c.check(); },
                    {"LipmStabilizerConfig.supportMargin", ">= 0 m", "-0.5"});
  expectConfigError([] { LipmStabilizerConfig c; c.k2 = NAN; c.check(); }, {"LipmStabilizerConfig.k2", "finite", "nan"});
  expectConfigError([] { DistributionConfig c; c.relaxedMomentWeight = 0; WrenchDistributor d(2, c); },
                    {"DistributionConfig.relaxedMomentWeight", "> 0 per (N m)^2", "got 0"});
  expectConfigError([&] { ContactWrenchEstimatorConfig c; c.momentRegularization = -1e-4;
                          ContactWrenchEstimator e(m, {}, {}, c); },
                    {"ContactWrenchEstimatorConfig.momentRegularization", "> 0 per (N m)^2", "-0.0001"});
  expectConfigError([] { ContactWrenchEstimatorConfig c; c.jointWeight = -1; c.check(); },
                    {"ContactWrenchEstimatorConfig.jointWeight", ">= 0"});
  expectConfigError([] { DampingControlConfig c; c.damping.y() = 0; DampingControl d(c); },
                    {"DampingControlConfig.damping[1]", "> 0 N s/m", "got 0"});
  expectConfigError([] { DampingControlConfig c; c.dt = 0; c.check(); }, {"DampingControlConfig.dt", "> 0 s"});
  expectConfigError([&] { OnlineSystemConfig c; c.dt = -0.002; OnlineSystem s(m, c); },
                    {"OnlineSystemConfig.dt: must be > 0 s, got -0.002"});
  expectConfigError([&] { OnlineSystemConfig c; c.friction = -0.1; OnlineSystem s(m, c); },
                    {"OnlineSystemConfig.friction", ">= 0", "-0.1"});
  expectConfigError([&] { OnlineSystemConfig c; c.distributionWeight[4] = 0; OnlineSystem s(m, c); },
                    {"OnlineSystemConfig.distributionWeight[4]", "> 0"});
  expectConfigError([&] { OnlineSystemConfig c; c.accelCutoffHz = NAN; OnlineSystem s(m, c); },
                    {"OnlineSystemConfig.accelCutoffHz", "> 0 Hz", "nan"});
  expectConfigError([&] { OnlineSystemConfig c; c.gyroDerivativeStages = 3; OnlineSystem s(m, c); },
                    {"OnlineSystemConfig.gyroDerivativeStages", "1 or 2", "3"});
  expectConfigError([&] { OnlineSystemConfig c; c.gyroDerivativeCutoffHz = 0; OnlineSystem s(m, c); },
                    {"OnlineSystemConfig.gyroDerivativeCutoffHz", "> 0 Hz", "0"});
  expectConfigError([&] { OnlineSystemConfig c; c.stabilizer.maxCorrection = -1; OnlineSystem s(m, c); },
                    {"LipmStabilizerConfig.maxCorrection", ">= 0 m"});
  expectConfigError([&] { OnlineSystemConfig c; c.kp.assign(5, 1.0); OnlineSystem s(m, c); },
                    {"OnlineSystemConfig.kp", "33", "got 5"});
  expectConfigError([&] { OnlineSystemConfig c; c.zmpHeightContacts = {99}; OnlineSystem s(m, c); },
                    {"OnlineSystemConfig.zmpHeightContacts", "got 99"});
  // The defaults are valid, and the stabilizer runs at the online system's period (one owner of dt).
  OnlineSystemConfig c;
  c.dt = 0.001;
  c.stabilizer.dt = 0.5;
  const OnlineSystem s(m, c);
  EXPECT_EQ(s.config().stabilizer.dt, 0.001);
}
