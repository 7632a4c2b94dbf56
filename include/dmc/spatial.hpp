// Spatial algebra: rigid transforms, twists, wrenches and rigid-body inertias.
//
// Conventions (the one place they are written; everything in dmc follows them):
// * SI units. World frame: z up, gravity (0, 0, -9.80665) by default.
// * SE3 {R, p} is the placement of a frame B in a frame A: x_A = R x_B + p.
// * Spatial vectors are ordered LINEAR FIRST: a twist is [v; w] (v = velocity of the point at the frame
//   origin, w = angular velocity), a wrench is [f; n] (n = moment about the frame origin). Both are
//   expressed in the axes of the frame they are attached to unless a function says otherwise.
// * Free-flyer configuration: q = [p (3), quaternion (x, y, z, w) (4)], the root placement in the world;
//   its velocity is the twist of the root in the ROOT (local) frame: [v_local; w_local]. Integration is
//   q (+) v = q * exp(v) (right, local increment).
// * Reference frames for Jacobians, velocities and wrenches: see ReferenceFrame below.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

namespace dmc {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Quat = Eigen::Quaterniond;
using VecX = Eigen::VectorXd;
using MatX = Eigen::MatrixXd;
using Mat6X = Eigen::Matrix<double, 6, Eigen::Dynamic>;
using Mat3X = Eigen::Matrix<double, 3, Eigen::Dynamic>;

/// Where a velocity, acceleration, Jacobian or wrench of a frame F is expressed.
enum class ReferenceFrame {
  Local,         ///< F's axes, about/at F's origin (body twist / body wrench).
  WorldAligned,  ///< world axes, about/at F's origin (p-dot and w in world; force and moment about F).
  World,         ///< world axes, about/at the world origin (spatial twist / wrench, Featherstone style).
};

inline Mat3 skew(const Vec3& v) {
  Mat3 S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

/// What twists and wrenches share: a linear and an angular 3-vector and their linear algebra. `D` is the
/// concrete type (Motion or Force), so the two never mix by accident.
template <class D>
struct SpatialPair {
  Vec3 lin = Vec3::Zero();
  Vec3 ang = Vec3::Zero();
  SpatialPair() = default;
  SpatialPair(const Vec3& l, const Vec3& a) : lin(l), ang(a) {}
  static D Zero() { return D(); }
  Vec6 toVector() const { Vec6 x; x << lin, ang; return x; }
  static D fromVector(const Eigen::Ref<const Vec6>& x) { return D(x.head<3>(), x.tail<3>()); }
  D operator+(const D& o) const { return D(lin + o.lin, ang + o.ang); }
  D operator-(const D& o) const { return D(lin - o.lin, ang - o.ang); }
  D operator*(double s) const { return D(lin * s, ang * s); }
  D& operator+=(const D& o) { lin += o.lin; ang += o.ang; return self(); }
  D& operator-=(const D& o) { lin -= o.lin; ang -= o.ang; return self(); }

 private:
  D& self() { return static_cast<D&>(*this); }
};

/// Twist [v; w].
struct Motion : SpatialPair<Motion> {
  using SpatialPair::SpatialPair;
  /// Motion cross product (this x m): the rate of change of m carried along with this twist.
  Motion cross(const Motion& m) const { return {ang.cross(m.lin) + lin.cross(m.ang), ang.cross(m.ang)}; }
};

/// Wrench [f; n]: lin the force, ang the moment about the frame origin.
struct Force : SpatialPair<Force> {
  using SpatialPair::SpatialPair;
  /// Power m . f.
  double dot(const Motion& m) const { return lin.dot(m.lin) + ang.dot(m.ang); }
};

/// Dual cross product m x* f.
inline Force crossForce(const Motion& m, const Force& f) {
  return {m.ang.cross(f.lin), m.ang.cross(f.ang) + m.lin.cross(f.lin)};
}

/// Placement of frame B in frame A.
struct SE3 {
  Mat3 R = Mat3::Identity();
  Vec3 p = Vec3::Zero();
  SE3() = default;
  SE3(const Mat3& r, const Vec3& t) : R(r), p(t) {}
  static SE3 Identity() { return {}; }
  SE3 operator*(const SE3& o) const { return {R * o.R, R * o.p + p}; }
  SE3 inverse() const { return {R.transpose(), -(R.transpose() * p)}; }
  Vec3 act(const Vec3& x) const { return R * x + p; }
  Vec3 actInv(const Vec3& x) const { return R.transpose() * (x - p); }
  /// B-frame twist -> A-frame twist.
  Motion act(const Motion& m) const {
    const Vec3 w = R * m.ang;
    return {R * m.lin + p.cross(w), w};
  }
  /// A-frame twist -> B-frame twist.
  Motion actInv(const Motion& m) const {
    return {R.transpose() * (m.lin - p.cross(m.ang)), R.transpose() * m.ang};
  }
  /// B-frame wrench -> A-frame wrench.
  Force act(const Force& f) const {
    const Vec3 fa = R * f.lin;
    return {fa, R * f.ang + p.cross(fa)};
  }
  /// A-frame wrench -> B-frame wrench.
  Force actInv(const Force& f) const {
    return {R.transpose() * f.lin, R.transpose() * (f.ang - p.cross(f.lin))};
  }
  /// 6x6 twist transform (linear first) for code that needs matrices.
  Mat6 toActionMatrix() const {
    Mat6 X;
    X << R, skew(p) * R, Mat3::Zero(), R;
    return X;
  }
  bool isApprox(const SE3& o, double tol = 1e-12) const {
    return R.isApprox(o.R, tol) && (p - o.p).norm() <= tol * (1.0 + p.norm());
  }
};

/// Rigid-body inertia in a body frame: mass, centre of mass, rotational inertia about the CoM (body axes).
struct Inertia {
  double mass = 0.0;
  Vec3 com = Vec3::Zero();
  Mat3 Ic = Mat3::Zero();
  Inertia() = default;
  Inertia(double m, const Vec3& c, const Mat3& I) : mass(m), com(c), Ic(I) {}
  static Inertia Zero() { return {}; }
  /// Momentum I * m of a body moving with twist m (both in this frame).
  Force operator*(const Motion& m) const {
    const Vec3 f = mass * (m.lin - com.cross(m.ang));
    return {f, Ic * m.ang + com.cross(f)};
  }
  /// Rotational inertia about the frame origin.
  Mat3 inertiaAtOrigin() const { return Ic - mass * skew(com) * skew(com); }
  /// Express in frame A, given the placement of this body frame in A.
  Inertia transformed(const SE3& AMB) const {
    return {mass, AMB.act(com), AMB.R * Ic * AMB.R.transpose()};
  }
  /// Sum of two inertias expressed in the same frame (parallel-axis theorem).
  Inertia operator+(const Inertia& o) const {
    const double m = mass + o.mass;
    if (m <= 0.0) return Inertia::Zero();
    const Vec3 c = (mass * com + o.mass * o.com) / m;
    const Vec3 d1 = com - c, d2 = o.com - c;
    const Mat3 I = Ic - mass * skew(d1) * skew(d1) + o.Ic - o.mass * skew(d2) * skew(d2);
    return {m, c, I};
  }
  Mat6 toMatrix() const {
    Mat6 M;
    const Mat3 C = skew(com);
    M << mass * Mat3::Identity(), -mass * C, mass * C, Ic - mass * C * C;
    return M;
  }
};

/// Inertia about the world origin in world axes: mass m, first moment h = m c, rotational inertia about the
/// origin. Additive, which is what composite-body algorithms want.
struct WorldInertia {
  double m = 0.0;
  Vec3 h = Vec3::Zero();
  Mat3 I = Mat3::Zero();
  static WorldInertia fromBody(const Inertia& Y, const SE3& oMi) {
    WorldInertia w;
    w.m = Y.mass;
    const Vec3 c = oMi.act(Y.com);
    w.h = Y.mass * c;
    const Mat3 Rc = oMi.R * Y.Ic * oMi.R.transpose();
    // I_o = Ic - m [c]x [c]x = Ic + m (|c|^2 1 - c c^T)
    w.I = Rc + Y.mass * (c.squaredNorm() * Mat3::Identity() - c * c.transpose());
    return w;
  }
  WorldInertia& operator+=(const WorldInertia& o) { m += o.m; h += o.h; I += o.I; return *this; }
  Force operator*(const Motion& v) const { return {m * v.lin - h.cross(v.ang), I * v.ang + h.cross(v.lin)}; }
};

/// Rotation about a unit axis (Rodrigues).
inline Mat3 axisRotation(const Vec3& axis, double angle) {
  const double c = std::cos(angle), s = std::sin(angle), t = 1.0 - c;
  const double x = axis.x(), y = axis.y(), z = axis.z();
  Mat3 R;
  R << t * x * x + c, t * x * y - s * z, t * x * z + s * y,
       t * x * y + s * z, t * y * y + c, t * y * z - s * x,
       t * x * z - s * y, t * y * z + s * x, t * z * z + c;
  return R;
}

/// URDF rpy: R = Rz(yaw) Ry(pitch) Rx(roll).
inline Mat3 rpyToMatrix(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(pitch, Vec3::UnitY()) *
          Eigen::AngleAxisd(roll, Vec3::UnitX())).toRotationMatrix();
}

/// SO(3) exponential of a rotation vector.
inline Mat3 exp3(const Vec3& w) {
  const double th = w.norm();
  if (th < 1e-12) return Mat3::Identity() + skew(w);
  return axisRotation(w / th, th);
}

/// SO(3) logarithm (rotation vector), robust near 0 and pi.
inline Vec3 log3(const Mat3& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.axis() * aa.angle();
}

/// SE(3) exponential of a body twist [v; w] applied for unit time: the displacement it produces.
inline SE3 exp6(const Motion& nu) {
  const Vec3& w = nu.ang;
  const double th2 = w.squaredNorm(), th = std::sqrt(th2);
  const Mat3 W = skew(w);
  double a, b;  // V = I + a W + b W^2
  if (th < 1e-4) {
    a = 0.5 - th2 / 24.0;
    b = 1.0 / 6.0 - th2 / 120.0;
  } else {
    a = (1.0 - std::cos(th)) / th2;
    b = (th - std::sin(th)) / (th2 * th);
  }
  const Mat3 V = Mat3::Identity() + a * W + b * W * W;
  return {exp3(w), V * nu.lin};
}

/// SE(3) logarithm: the body twist that exp6 maps to M.
inline Motion log6(const SE3& M) {
  const Vec3 w = log3(M.R);
  const double th2 = w.squaredNorm(), th = std::sqrt(th2);
  const Mat3 W = skew(w);
  double c;  // V^-1 = I - W/2 + c W^2
  if (th < 1e-4) {
    c = 1.0 / 12.0 + th2 / 720.0;
  } else {
    c = (1.0 - th * std::sin(th) / (2.0 * (1.0 - std::cos(th)))) / th2;
  }
  const Mat3 Vinv = Mat3::Identity() - 0.5 * W + c * W * W;
  return {Vinv * M.p, w};
}

}  // namespace dmc
