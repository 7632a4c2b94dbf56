// Kinematics and dynamics against finite differences, analytic cases and physical identities.
#include "test_support.hpp"

using namespace dmc;

namespace {

struct Models {
  static const std::vector<std::pair<std::string, Model>>& all() {
    static const std::vector<std::pair<std::string, Model>> v = [] {
      std::vector<std::pair<std::string, Model>> r;
      r.emplace_back("dmc_jaxon", urdf::loadRobot(test::dmcJaxonSide()));
      r.emplace_back("mixed_free", urdf::loadUrdf(test::sourcePath("tests/data/mixed_joints.urdf")));
      r.emplace_back("mixed_fixed", urdf::loadUrdf(test::sourcePath("tests/data/mixed_joints.urdf"), {JointType::Fixed}));
      if (test::haveJaxon()) r.emplace_back("jaxon", urdf::loadRobot(test::jaxonSide()));
      return r;
    }();
    return v;
  }
};

VecX along(const Model& m, const VecX& q, const VecX& v, double t) { return integrate(m, q, VecX(v * t)); }

Motion placementRate(const SE3& Mm, const SE3& Mp, double h) {  // body twist of a placement path, central
  return log6(Mm.inverse() * Mp) * (0.5 / h);
}

constexpr double kH = 1e-6;

}  // namespace

TEST(Kinematics, FrameJacobiansAreFrameVelocitiesAndMatchFiniteDifferences) {
  for (const auto& [name, m] : Models::all()) {
    Data d(m);
    std::mt19937_64 rng(7);
    Mat6X J(6, m.nv);
    for (int k = 0; k < 10; ++k) {
      const VecX q = randomConfiguration(m, rng), v = test::randomVector(m.nv, rng);
      for (Index f = 0; f < static_cast<Index>(m.frames.size()); ++f) {
        forwardKinematics(m, d, along(m, q, v, -kH));
        const SE3 Mm = updateFramePlacement(m, d, f);
        forwardKinematics(m, d, along(m, q, v, kH));
        const SE3 Mp = updateFramePlacement(m, d, f);
        const Motion local = placementRate(Mm, Mp, kH);
        forwardKinematics(m, d, q, v);
        const SE3 oMf = updateFramePlacement(m, d, f);
        const Motion expect[3] = {local, Motion(oMf.R * local.lin, oMf.R * local.ang), oMf.act(local)};
        computeJointJacobians(m, d, q);
        for (int r = 0; r < 3; ++r) {
          const auto rf = static_cast<ReferenceFrame>(r);
          getFrameJacobian(m, d, f, rf, J);
          EXPECT_LT((J * v - expect[r].toVector()).norm(), 1e-6 * (1 + v.norm())) << name << " " << m.frames[f].name << " rf " << r;
          forwardKinematics(m, d, q, v);
          EXPECT_LT((frameVelocity(m, d, f, rf).toVector() - J * v).norm(), 1e-12 * (1 + v.norm()));
        }
      }
    }
  }
}

TEST(Kinematics, JdotVMatchesFiniteDifferenceOfJv) {
  for (const auto& [name, m] : Models::all()) {
    Data d(m);
    std::mt19937_64 rng(8);
    Mat6X Jm(6, m.nv), Jp(6, m.nv);
    const double h = 1e-5;
    for (int k = 0; k < 10; ++k) {
      const VecX q = randomConfiguration(m, rng), v = test::randomVector(m.nv, rng);
      for (const auto& c : m.frames) {
        const Index f = m.frameId(c.name);
        for (int r = 0; r < 3; ++r) {
          const auto rf = static_cast<ReferenceFrame>(r);
          computeFrameJacobian(m, d, along(m, q, v, -h), f, rf, Jm);
          computeFrameJacobian(m, d, along(m, q, v, h), f, rf, Jp);
          const Vec6 fd = (Jp * v - Jm * v) / (2 * h);
          const Vec6 an = frameJdotV(m, d, q, v, f, rf).toVector();
          EXPECT_LT((an - fd).norm(), 1e-5 * (1 + fd.norm())) << name << " " << c.name << " rf " << r;
        }
      }
    }
  }
}

TEST(Kinematics, ClassicalAccelerationIsJqddPlusJdotV) {
  const Model m = urdf::loadRobot(test::dmcJaxonSide());
  Data d(m);
  std::mt19937_64 rng(9);
  Mat6X J(6, m.nv);
  const VecX q = randomConfiguration(m, rng), v = test::randomVector(m.nv, rng), a = test::randomVector(m.nv, rng);
  for (const auto& c : m.contacts) {
    const Vec6 drift = frameJdotV(m, d, q, v, c.frame, ReferenceFrame::WorldAligned).toVector();
    computeFrameJacobian(m, d, q, c.frame, ReferenceFrame::WorldAligned, J);
    forwardKinematics(m, d, q, v, a);
    const Vec6 acc = frameClassicalAcceleration(m, d, c.frame, ReferenceFrame::WorldAligned).toVector();
    EXPECT_LT((acc - (J * a + drift)).norm(), 1e-10 * (1 + acc.norm())) << c.name;
  }
}

TEST(CenterOfMass, JacobianAndVelocityMatchFiniteDifferences) {
  for (const auto& [name, m] : Models::all()) {
    Data d(m);
    std::mt19937_64 rng(10);
    for (int k = 0; k < 20; ++k) {
      const VecX q = randomConfiguration(m, rng), v = test::randomVector(m.nv, rng);
      const Vec3 cm = centerOfMass(m, d, along(m, q, v, -kH));
      const Vec3 cp = centerOfMass(m, d, along(m, q, v, kH));
      const Vec3 fd = (cp - cm) / (2 * kH);
      jacobianCenterOfMass(m, d, q);
      const Vec3 jv = d.Jcom * v;
      EXPECT_LT((jv - fd).norm(), 1e-6 * (1 + fd.norm())) << name;
      centerOfMass(m, d, q, v);
      EXPECT_LT((d.vcom - jv).norm(), 1e-12 * (1 + jv.norm())) << name;
    }
  }
}

TEST(Dynamics, MassMatrixIsSymmetricPositiveDefiniteAndConsistentWithRnea) {
  for (const auto& [name, m] : Models::all()) {
    Data d(m);
    std::mt19937_64 rng(11);
    for (int k = 0; k < 20; ++k) {
      const VecX q = randomConfiguration(m, rng);
      const MatX M = crba(m, d, q);
      EXPECT_EQ((M - M.transpose()).cwiseAbs().maxCoeff(), 0.0) << name;
      Eigen::SelfAdjointEigenSolver<MatX> es(M);
      EXPECT_GT(es.eigenvalues().minCoeff(), 0.0) << name;
      const VecX zero = VecX::Zero(m.nv);
      const VecX g = rnea(m, d, q, zero, zero);
      EXPECT_LT((computeGeneralizedGravity(m, d, q) - g).norm(), 1e-11 * (1 + g.norm())) << name;
      const VecX a = test::randomVector(m.nv, rng);
      const VecX Ma = rnea(m, d, q, zero, a) - g;
      EXPECT_LT((M * a - Ma).norm(), 1e-11 * (1 + Ma.norm())) << name;
    }
  }
}

TEST(TreeCholesky, FactorsWithoutFillInAndSolvesLikeADenseCholesky) {
  // M = L^T D L with L only along each coordinate's ancestors (reassembled entry by entry, the zero
  // cross-branch entries included), and M x = b solved as Eigen's dense LLT solves it.
  for (const auto& [name, m] : Models::all()) {
    Data d(m);
    std::mt19937_64 rng(13);
    for (int k = 0; k < 10; ++k) {
      MatX M = crba(m, d, randomConfiguration(m, rng));
      for (int i = 0; i < m.nv; ++i) M(i, i) += 0.05 * (i % 3);  // a rotor-inertia-like diagonal
      ASSERT_TRUE(treeFactor(m, d, M)) << name;
      MatX L = MatX::Identity(m.nv, m.nv);
      VecX D(m.nv);
      for (int r = 0; r < m.nv; ++r) {
        D[r] = d.Mfactor(r, r);
        for (int a = d.parentV[r]; a >= 0; a = d.parentV[a]) L(r, a) = d.Mfactor(a, r);  // stored as L^T
      }
      EXPECT_LT((L.transpose() * D.asDiagonal() * L - M).cwiseAbs().maxCoeff(), 1e-12 * M.cwiseAbs().maxCoeff())
          << name;
      const VecX b = test::randomVector(m.nv, rng);
      VecX x = b;
      treeSolveInPlace(m, d, x);
      const VecX ref = M.llt().solve(b);
      EXPECT_LT((x - ref).norm(), 1e-10 * ref.norm()) << name;
      EXPECT_LT((M * x - b).norm(), 1e-10 * b.norm()) << name;
    }
  }
}

TEST(TreeCholesky, TheFactorAndSolveAreThoseOfTheParentWalkToTheLastBit) {
  // Featherstone's LTDL walking parents (RBDA sec. 6.5), with the factor's own operations per entry (a =
  // H(i, k) / D(k) as a product with 1 / D(k)). The ancestor lists and their loop order must change no
  // entry's arithmetic: the plant's trajectories are compared bit for bit across builds (on x86-64, whose
  // baseline has no fused multiply-add for a compiler to contract either side into).
  for (const auto& [name, m] : Models::all()) {
    Data d(m);
    std::mt19937_64 rng(29);
    MatX M = crba(m, d, randomConfiguration(m, rng));
    for (int i = 0; i < m.nv; ++i) M(i, i) += 0.05 * (i % 3);
    ASSERT_TRUE(treeFactor(m, d, M)) << name;
    MatX H = MatX::Zero(m.nv, m.nv);
    for (int k = 0; k < m.nv; ++k)
      for (int i = k; i >= 0; i = d.parentV[i]) H(i, k) = M(k, i);
    for (int k = m.nv - 1; k >= 0; --k) {
      const double inverse = 1.0 / H(k, k);
      for (int i = d.parentV[k]; i >= 0; i = d.parentV[i]) {
        const double a = H(i, k) * inverse;
        for (int j = i; j >= 0; j = d.parentV[j]) H(j, i) -= a * H(j, k);
        H(i, k) = a;
      }
    }
    for (int k = 0; k < m.nv; ++k)
      for (int i = k; i >= 0; i = d.parentV[i]) ASSERT_EQ(d.Mfactor(i, k), H(i, k)) << name << " (" << i << ", " << k << ")";
    const VecX b = test::randomVector(m.nv, rng);
    VecX x = b, y = b;
    treeSolveInPlace(m, d, x);
    for (int k = m.nv - 1; k >= 0; --k)
      for (int i = d.parentV[k]; i >= 0; i = d.parentV[i]) y[i] -= H(i, k) * y[k];
    for (int k = 0; k < m.nv; ++k) y[k] /= H(k, k);
    for (int k = 0; k < m.nv; ++k)
      for (int i = d.parentV[k]; i >= 0; i = d.parentV[i]) y[k] -= H(i, k) * y[i];
    for (int k = 0; k < m.nv; ++k) ASSERT_EQ(x[k], y[k]) << name << " coordinate " << k;
  }
}

TEST(TreeCholesky, RefusesAMatrixThatIsNotPositiveDefiniteAndAWrongSize) {
  const Model& m = Models::all().front().second;
  Data d(m);
  MatX M = crba(m, d, neutral(m));
  MatX bad = M;
  bad(m.nv - 1, m.nv - 1) = -1.0;  // a leaf's pivot
  EXPECT_FALSE(treeFactor(m, d, bad));
  bad = M;
  bad(0, 0) = std::numeric_limits<double>::quiet_NaN();  // the root's pivot, reached last
  EXPECT_FALSE(treeFactor(m, d, bad));
  EXPECT_TRUE(treeFactor(m, d, M));
  EXPECT_THROW(treeFactor(m, d, MatX::Identity(m.nv - 1, m.nv - 1)), std::invalid_argument);
  VecX shortX = VecX::Zero(m.nv - 1);
  EXPECT_THROW(treeSolveInPlace(m, d, shortX), std::invalid_argument);
}

TEST(Dynamics, KineticEnergyRateEqualsPowerOfGeneralizedForces) {
  // Along q(t) = q (+) (v t + a t^2 / 2), v(t) = v + a t: dT/dt = v . (ID(q, v, a) - g(q)).
  for (const auto& [name, m] : Models::all()) {
    Data d(m);
    std::mt19937_64 rng(12);
    const double h = 1e-5;
    for (int k = 0; k < 20; ++k) {
      const VecX q = randomConfiguration(m, rng), v = test::randomVector(m.nv, rng), a = test::randomVector(m.nv, rng);
      auto T = [&](double t) {
        return kineticEnergy(m, d, integrate(m, q, VecX(v * t + 0.5 * a * t * t)), VecX(v + a * t));
      };
      const double rate = (T(h) - T(-h)) / (2 * h);
      const VecX tau = rnea(m, d, q, v, a);
      const double power = v.dot(tau - computeGeneralizedGravity(m, d, q));
      EXPECT_NEAR(rate, power, 1e-6 * (1 + std::abs(power))) << name;
    }
  }
}

TEST(Dynamics, PotentialEnergyGradientIsGravity) {
  const Model m = urdf::loadRobot(test::dmcJaxonSide());
  Data d(m);
  std::mt19937_64 rng(13);
  const VecX q = randomConfiguration(m, rng), v = test::randomVector(m.nv, rng);
  const double dV = (potentialEnergy(m, d, along(m, q, v, kH)) - potentialEnergy(m, d, along(m, q, v, -kH))) / (2 * kH);
  EXPECT_NEAR(dV, computeGeneralizedGravity(m, d, q).dot(v), 1e-6);
}

TEST(Dynamics, FreeFallNeedsNoForce) {
  // Every body accelerating with gravity, at rest: no joint or root force is needed.
  const Model m = urdf::loadRobot(test::dmcJaxonSide());
  Data d(m);
  std::mt19937_64 rng(14);
  const VecX q = randomConfiguration(m, rng);
  forwardKinematics(m, d, q);
  VecX a = VecX::Zero(m.nv);
  a.head<3>() = d.oMi[0].R.transpose() * m.gravity;
  EXPECT_LT(rnea(m, d, q, VecX::Zero(m.nv), a).norm(), 1e-10);
}

TEST(Dynamics, PendulumMatchesTheAnalyticEquation) {
  // Fixed base, one revolute joint about y, rod of mass mr and length l hanging along -z.
  ModelBuilder b("pendulum");
  const double mr = 2.0, l = 0.5, Ic = mr * l * l / 12.0;
  b.addLink({"base", Inertia(1.0, Vec3::Zero(), Mat3::Identity() * 0.01)});
  b.addLink({"rod", Inertia(mr, Vec3(0, 0, -l / 2), Vec3(Ic, Ic, 1e-6).asDiagonal().toDenseMatrix())});
  JointSpec j;
  j.name = "hinge"; j.parent = "base"; j.child = "rod"; j.axis = Vec3::UnitY();
  b.addJoint(j);
  const Model m = b.build(JointType::Fixed);
  ASSERT_EQ(m.nv, 1);
  Data d(m);
  const double g = 9.80665;
  for (double th : {0.0, 0.3, -1.2, 2.5}) {
    VecX q(1), v(1), a(1);
    q << th; v << 1.7; a << -0.4;
    // Rotating about +y moves the rod's end toward -x; gravity torque about +y is -mr g (l/2) sin(th).
    const double expect = (Ic + mr * l * l / 4) * a[0] + mr * g * (l / 2) * std::sin(th);
    EXPECT_NEAR(rnea(m, d, q, v, a)[0], expect, 1e-12);
    EXPECT_NEAR(crba(m, d, q)(0, 0), Ic + mr * l * l / 4, 1e-14);
  }
}

TEST(Dynamics, ExternalWrenchEntersAsMinusJacobianTranspose) {
  const Model m = urdf::loadRobot(test::dmcJaxonSide());
  Data d(m);
  std::mt19937_64 rng(15);
  const VecX q = randomConfiguration(m, rng), v = test::randomVector(m.nv, rng), a = test::randomVector(m.nv, rng);
  const VecX tau0 = rnea(m, d, q, v, a);
  Mat6X J(6, m.nv);
  for (const auto& c : m.contacts)
    for (int r = 0; r < 3; ++r) {
      const auto rf = static_cast<ReferenceFrame>(r);
      const Force w = Force::fromVector(test::randomVector(6, rng, 30.0));
      const std::vector<FrameWrench> fext{{c.frame, w, rf}};
      const VecX tau = rnea(m, d, q, v, a, fext);
      computeFrameJacobian(m, d, q, c.frame, rf, J);
      EXPECT_LT((tau - (tau0 - J.transpose() * w.toVector())).norm(), 1e-10 * (1 + tau.norm())) << c.name << " rf " << r;
    }
}

// One wrench per body (a simulator's per-body force sums): each enters as minus its body's world Jacobian
// transposed, all of them at once, in each of the three expressions (world origin; body origin in world
// axes; body axes), and a zero array changes nothing.
TEST(Dynamics, BodyWrenchesEnterAsMinusTheirBodiesJacobiansTransposed) {
  const Model m = urdf::loadRobot(test::dmcJaxonSide());
  Data d(m);
  std::mt19937_64 rng(16);
  const VecX q = randomConfiguration(m, rng), v = test::randomVector(m.nv, rng), a = test::randomVector(m.nv, rng);
  const VecX tau0 = rnea(m, d, q, v, a);
  const auto nb = static_cast<std::size_t>(m.nbodies);
  std::vector<Force> world(nb), aligned(nb), local(nb);
  EXPECT_LT((rneaBodyWrenches(m, d, q, v, a, world.data(), ReferenceFrame::World) - tau0).norm(), 1e-12 * (1 + tau0.norm()));
  VecX expected = tau0;
  computeJointJacobians(m, d, q);
  for (Index b = 0; b < m.nbodies; ++b) {
    const auto i = static_cast<std::size_t>(b);
    world[i] = Force::fromVector(test::randomVector(6, rng, 30.0));
    const SE3& X = d.oMi[b];
    aligned[i] = Force(world[i].lin, world[i].ang - X.p.cross(world[i].lin));
    local[i] = Force(X.R.transpose() * aligned[i].lin, X.R.transpose() * aligned[i].ang);
    // The body's world Jacobian: the columns of its joint and its ancestors' (zero elsewhere).
    for (Index k = b; k >= 0; k = m.parent[k])
      for (int c = 0; c < m.jointNv[static_cast<std::size_t>(k)]; ++c) {
        const Index col = m.idxV[k] + c;
        expected[col] -= world[i].dot(Motion::fromVector(d.J.col(col)));
      }
  }
  const std::pair<ReferenceFrame, const std::vector<Force>*> cases[] = {
      {ReferenceFrame::World, &world}, {ReferenceFrame::WorldAligned, &aligned}, {ReferenceFrame::Local, &local}};
  for (const auto& [rf, w] : cases) {
    const VecX tau = rneaBodyWrenches(m, d, q, v, a, w->data(), rf);
    EXPECT_LT((tau - expected).norm(), 1e-10 * (1 + tau.norm())) << "rf " << static_cast<int>(rf);
  }
  EXPECT_GT((expected - tau0).norm(), 1.0);  // the wrenches moved it
}

TEST(Configuration, IntegrateAndDifferenceAreInverse) {
  for (const auto& [name, m] : Models::all()) {
    std::mt19937_64 rng(16);
    for (int k = 0; k < 50; ++k) {
      const VecX q0 = randomConfiguration(m, rng);
      const VecX v = test::randomVector(m.nv, rng, 0.5);
      const VecX q1 = integrate(m, q0, v);
      if (m.hasFreeFlyer()) {
        EXPECT_NEAR(q1.segment<4>(3).norm(), 1.0, 1e-12);
      }
      EXPECT_LT((difference(m, q0, q1) - v).norm(), 1e-9) << name;
      const VecX q2 = randomConfiguration(m, rng);
      const VecX back = integrate(m, q0, difference(m, q0, q2));
      EXPECT_LT(difference(m, q2, back).norm(), 1e-9) << name;
    }
  }
}

TEST(Configuration, NeutralAndRandomRespectLimits) {
  for (const auto& [name, m] : Models::all()) {
    std::mt19937_64 rng(17);
    for (int k = 0; k < 20; ++k) {
      const VecX q = k == 0 ? neutral(m) : randomConfiguration(m, rng);
      for (Index b = 1; b < m.nbodies; ++b) {
        const int i = m.idxQ[b];
        EXPECT_GE(q[i], m.lowerPositionLimit[i]) << name << " " << m.jointNames[b];
        EXPECT_LE(q[i], m.upperPositionLimit[i]) << name << " " << m.jointNames[b];
      }
    }
  }
}

// Entry checks: a vector argument of the wrong size throws std::invalid_argument naming the function and
// the argument (DMC_CHECK_ARGUMENT_SIZE), before anything reads it.
TEST(ArgumentChecks, WrongSizesNameTheFunctionAndTheArgument) {
  const Model& m = test::dmcJaxon();
  Data d(m);
  const VecX q = neutral(m), v = VecX::Zero(m.nv), shortQ = VecX::Zero(3), shortV = VecX::Zero(m.nv - 1);
  auto expectNamed = [](auto f, const std::string& what, const std::string& sizes) {
    try {
      f();
      ADD_FAILURE() << "no throw for " << what;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(what + " has size " + sizes), std::string::npos) << e.what();
    }
  };
  const std::string q3 = "3, expected " + std::to_string(m.nq), vShort = std::to_string(m.nv - 1) + ", expected " +
                                                                      std::to_string(m.nv);
  expectNamed([&] { forwardKinematics(m, d, shortQ); }, "forwardKinematics: q", q3);
  expectNamed([&] { forwardKinematics(m, d, q, shortV); }, "forwardKinematics: v", vShort);
  expectNamed([&] { forwardKinematics(m, d, q, v, shortV); }, "forwardKinematics: a", vShort);
  expectNamed([&] { rnea(m, d, shortQ, v, v); }, "rnea: q", q3);
  expectNamed([&] { rnea(m, d, q, v, shortV); }, "rnea: a", vShort);
  expectNamed([&] { crba(m, d, shortQ); }, "crba: q", q3);
  expectNamed([&] { computeJointJacobians(m, d, shortQ); }, "computeJointJacobians: q", q3);
  expectNamed([&] { centerOfMass(m, d, q, shortV); }, "centerOfMass: v", vShort);
  expectNamed([&] { jacobianCenterOfMass(m, d, shortQ); }, "jacobianCenterOfMass: q", q3);
  expectNamed([&] { computeGeneralizedGravity(m, d, shortQ); }, "computeGeneralizedGravity: q", q3);
  expectNamed([&] { kineticEnergy(m, d, q, shortV); }, "kineticEnergy: v", vShort);
  expectNamed([&] { potentialEnergy(m, d, shortQ); }, "potentialEnergy: q", q3);
  expectNamed([&] { integrate(m, q, shortV); }, "integrate: v", vShort);
  expectNamed([&] { difference(m, shortQ, q); }, "difference: q0", q3);
  Mat6X J(6, m.nv - 1);
  computeJointJacobians(m, d, q);
  expectNamed([&] { getFrameJacobian(m, d, 0, ReferenceFrame::Local, J); }, "getFrameJacobian: J columns", vShort);
  IkWorkspace w;
  VecX qs = shortQ;
  expectNamed([&] { inverseKinematics(m, d, w, qs, {{0, SE3::Identity()}}, {6}); }, "inverseKinematics: q", q3);
  // The right sizes pass.
  EXPECT_NO_THROW(rnea(m, d, q, v, v));
}
