// The compliance-control baseline the paper compares against (section II-A, the impact experiment): on
// stiff position-controlled joints, each sensed end effector's reference placement is displaced by a
// damping (admittance) law driven by the force error,
//
//   D dx/dt = (f_meas - f_ref) - K dx,     |dx| <= dxMax,
//
// per axis in world axes (a pure damper with a spring back to the plan: the hrpsys "damping control"), and
// the displacement becomes joint references by damped least squares on the end effector's Jacobian,
// restricted to the joints that move it. Runs at the whole-body rate; the joints do the rest at 40 kHz.
#pragma once

#include "config_check.hpp"
#include "data.hpp"
#include "forward_kinematics.hpp"
#include "jacobian.hpp"
#include "model.hpp"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <vector>

namespace dmc {

struct DampingControlConfig {
  Vec3 damping = Vec3::Constant(3000.0);  ///< D, N s/m (hrpsys-like values for a JAXON arm)
  Vec3 stiffness = Vec3::Constant(3000.0); ///< K, N/m: back to the plan (time constant D/K = 1 s)
  double maxDisplacement = 0.1;           ///< m
  double dt = 0.002;                      ///< s
  double ikDamping = 1e-3;                ///< damped least squares lambda^2, m^2

  /// Throws ConfigError naming the first bad field, its rule, unit and value.
  void check() const {
    config_check::Fields("DampingControlConfig")
        .positiveEach("damping", damping, "N s/m")
        .nonNegativeEach("stiffness", stiffness, "N/m")
        .nonNegative({{"maxDisplacement", maxDisplacement, "m"}, {"ikDamping", ikDamping, "m^2"}})
        .positive({{"dt", dt, "s"}});
  }
};

/// The force-error-driven displacement of one end effector.
class DampingControl {
 public:
  /// Throws ConfigError when c.check() does.
  explicit DampingControl(const DampingControlConfig& c = {}) : c_(c) { c_.check(); }
  void reset() { dx_.setZero(); }
  /// One period; forces in world axes, N. Returns the displacement (world, m). NaN inputs keep it.
  const Vec3& update(const Vec3& fMeas, const Vec3& fRef) {
    const Vec3 e = fMeas - fRef;
    if (!e.allFinite()) return dx_;
    for (int i = 0; i < 3; ++i) {
      // Implicit Euler of D dx' = e - K dx: stable for any dt.
      dx_[i] = (c_.damping[i] * dx_[i] + c_.dt * e[i]) / (c_.damping[i] + c_.dt * c_.stiffness[i]);
    }
    const double n = dx_.norm();
    limited_ = n > c_.maxDisplacement;
    if (limited_) dx_ *= c_.maxDisplacement / n;
    return dx_;
  }
  const Vec3& displacement() const { return dx_; }
  bool limited() const { return limited_; }
  const DampingControlConfig& config() const { return c_; }

 private:
  DampingControlConfig c_;
  Vec3 dx_ = Vec3::Zero();
  bool limited_ = false;
};

/// Joint references that move frame `frame` by `dx` (world, m) from q, using only the joints on the path
/// from the root to the frame (the root does not move). One damped-least-squares step: exact to first
/// order, which is what a 500 Hz loop needs for centimetre displacements. `q` is updated in place.
class EndEffectorOffset {
 public:
  EndEffectorOffset(const Model& m, Index frame, double lambda2 = 1e-3)
      : m_(m), d_(m), frame_(frame), lambda2_(lambda2), J_(Mat6X::Zero(6, m.nv)) {
    for (Index b = m.frames.at(frame).body; b > 0; b = m.parent[b])
      if (m.isActuated(b)) joints_.push_back(b);
    Jc_ = MatX::Zero(3, static_cast<Eigen::Index>(joints_.size()));
    dq_ = VecX::Zero(static_cast<Eigen::Index>(joints_.size()));
  }
  void apply(VecX& q, const Vec3& dx) {
    DMC_CHECK_ARGUMENT_SIZE(q.size(), m_.nq, "EndEffectorOffset::apply: q");
    if (!dx.allFinite() || dx.isZero(0.0)) return;
    computeFrameJacobian(m_, d_, q, frame_, ReferenceFrame::WorldAligned, J_);
    for (std::size_t i = 0; i < joints_.size(); ++i)
      Jc_.col(static_cast<Eigen::Index>(i)) = J_.block<3, 1>(0, m_.idxV[joints_[i]]);
    // dq = J^T (J J^T + lambda^2 I)^-1 dx
    const Mat3 A = Jc_ * Jc_.transpose() + lambda2_ * Mat3::Identity();
    const Vec3 y = A.llt().solve(dx);
    dq_.noalias() = Jc_.transpose() * y;
    for (std::size_t i = 0; i < joints_.size(); ++i) q[m_.idxQ[joints_[i]]] += dq_[static_cast<Eigen::Index>(i)];
  }
  /// The bodies of the joints it moves (frame's body up to the root).
  const std::vector<Index>& joints() const { return joints_; }

 private:
  const Model& m_;
  Data d_;
  Index frame_;
  double lambda2_;
  Mat6X J_;
  MatX Jc_;
  VecX dq_;
  std::vector<Index> joints_;
};

}  // namespace dmc
