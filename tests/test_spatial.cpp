#include "test_support.hpp"

using namespace dmc;

namespace {
SE3 randomSE3(std::mt19937_64& rng) {
  const VecX x = test::randomVector(6, rng);
  return {exp3(x.tail<3>()), x.head<3>()};
}
}  // namespace

TEST(Spatial, TransformsMatchTheirMatrices) {
  std::mt19937_64 rng(3);
  for (int k = 0; k < 50; ++k) {
    const SE3 X = randomSE3(rng);
    const Motion m = Motion::fromVector(test::randomVector(6, rng));
    const Force f = Force::fromVector(test::randomVector(6, rng));
    const Mat6 A = X.toActionMatrix();
    EXPECT_TRUE(X.act(m).toVector().isApprox(A * m.toVector(), 1e-12));
    EXPECT_TRUE(X.actInv(X.act(m)).toVector().isApprox(m.toVector(), 1e-12));
    // Wrenches transform with the dual (inverse transpose) so that power is frame independent.
    EXPECT_TRUE(X.act(f).toVector().isApprox(A.inverse().transpose() * f.toVector(), 1e-12));
    EXPECT_NEAR(X.act(f).dot(X.act(m)), f.dot(m), 1e-12);
    EXPECT_TRUE(X.actInv(X.act(f)).toVector().isApprox(f.toVector(), 1e-12));
    EXPECT_TRUE((X * X.inverse()).isApprox(SE3::Identity(), 1e-12));
  }
}

TEST(Spatial, CrossProductsAreDual) {
  std::mt19937_64 rng(4);
  for (int k = 0; k < 50; ++k) {
    const Motion a = Motion::fromVector(test::randomVector(6, rng));
    const Motion b = Motion::fromVector(test::randomVector(6, rng));
    const Force f = Force::fromVector(test::randomVector(6, rng));
    // (a x b) . f = -b . (a x* f)
    EXPECT_NEAR(a.cross(b).toVector().dot(f.toVector()), -crossForce(a, f).dot(b), 1e-12);
    // d/dt of exp(t a) b exp(-t a) at 0 equals a x b: check through the adjoint of a small screw.
    const double h = 1e-6;
    const SE3 E = exp6(a * h), Ei = exp6(a * -h);
    const Motion fd = (E.act(b) - Ei.act(b)) * (0.5 / h);
    EXPECT_TRUE(fd.toVector().isApprox(a.cross(b).toVector(), 1e-6));
  }
}

TEST(Spatial, InertiaActionMatchesMatrixAndParallelAxis) {
  std::mt19937_64 rng(5);
  for (int k = 0; k < 30; ++k) {
    const Vec3 c = test::randomVector(3, rng);
    Mat3 A = test::randomVector(9, rng).reshaped(3, 3);
    const Mat3 Ic = A * A.transpose() + Mat3::Identity();
    const Inertia I(2.5, c, Ic);
    const Motion v = Motion::fromVector(test::randomVector(6, rng));
    EXPECT_TRUE((I * v).toVector().isApprox(I.toMatrix() * v.toVector(), 1e-12));
    const SE3 X = randomSE3(rng);
    // Transforming the inertia and transforming the motion commute.
    EXPECT_TRUE(X.act(I * v).toVector().isApprox((WorldInertia::fromBody(I, X) * X.act(v)).toVector(), 1e-11));
    const Inertia S = I + I.transformed(X);
    EXPECT_TRUE((S * v).toVector().isApprox((I * v + I.transformed(X) * v).toVector(), 1e-11));
  }
}

TEST(Spatial, ExpLogRoundTrip) {
  std::mt19937_64 rng(6);
  for (int k = 0; k < 200; ++k) {
    Motion nu = Motion::fromVector(test::randomVector(6, rng));
    if (k % 3 == 0) nu.ang *= 1e-7;  // the small-angle branches
    if (nu.ang.norm() > 3.0) nu.ang *= 3.0 / nu.ang.norm();
    EXPECT_TRUE(log6(exp6(nu)).toVector().isApprox(nu.toVector(), 1e-9)) << k;
  }
  const Mat3 R = rpyToMatrix(0.1, -0.2, 0.3);
  EXPECT_TRUE(R.isApprox((Eigen::AngleAxisd(0.3, Vec3::UnitZ()) * Eigen::AngleAxisd(-0.2, Vec3::UnitY()) *
                          Eigen::AngleAxisd(0.1, Vec3::UnitX())).toRotationMatrix()));
}
