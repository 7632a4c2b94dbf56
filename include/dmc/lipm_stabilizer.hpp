// LIPM stabilizer (Kajita et al. 2010, as extended to multi-contact by Nozawa and used by Fukazawa et al.):
// the target ZMP is modified from the errors of the CoM position, the CoM velocity and the ZMP,
//
//   p*_zmp = p_ref + k1 (c_ref - c) + k2 (cdot_ref - cdot) + k3 (p_ref - p_meas),
//
// per horizontal axis. The gains place the poles of the linear inverted pendulum whose input is the ZMP
// (with the ZMP following its target as a first-order lag); the defaults are JAXON's real configuration.
// The measured CoM velocity is low-pass filtered (first order, 4 Hz by default) because it comes from
// differentiated kinematics. The result is clamped to the support region (see SupportPolygon) with a margin.
#pragma once

#include "config_check.hpp"
#include "spatial.hpp"
#include "support_polygon.hpp"

#include <cmath>

namespace dmc {

struct LipmStabilizerConfig {
  double k1 = -1.48412;   ///< CoM position error gain, m of ZMP per m (dimensionless)
  double k2 = -0.486727;  ///< CoM velocity error gain, m of ZMP per m/s, s
  double k3 = -0.198033;  ///< ZMP error gain, m per m (dimensionless)
  double comVelocityCutoffHz = 4.0;  ///< Hz, the measured CoM velocity's low-pass
  double dt = 0.002;           ///< control period, s (inside OnlineSystem: set from OnlineSystemConfig.dt)
  double supportMargin = 0.01; ///< m kept from the support region's boundary
  double maxCorrection = 0.15; ///< m: the modification is bounded before the support clamp

  /// Throws ConfigError naming the first bad field, its rule, unit and value.
  void check() const {
    config_check::Fields("LipmStabilizerConfig")
        .finite({{"k1", k1, ""}, {"k2", k2, "s"}, {"k3", k3, ""}})
        .positive({{"comVelocityCutoffHz", comVelocityCutoffHz, "Hz"}, {"dt", dt, "s"}})
        .nonNegative({{"supportMargin", supportMargin, "m"}, {"maxCorrection", maxCorrection, "m"}});
  }
};

struct LipmStabilizerOutput {
  Vec3 modifiedZmp = Vec3::Zero();  ///< p*_zmp (z = the reference ZMP's height)
  Vec3 filteredComVelocity = Vec3::Zero();
  bool clampedToSupport = false;    ///< the support region limited the result
  bool boundedCorrection = false;   ///< maxCorrection limited it
  bool measuredZmpValid = false;    ///< without a measured ZMP (in the air) its term is left out
};

class LipmStabilizer {
 public:
  /// Throws ConfigError when c.check() does.
  explicit LipmStabilizer(const LipmStabilizerConfig& c = {}) : c_(c) {
    c_.check();
    reset();
  }

  void reset() {
    initialized_ = false;
    vf_.setZero();
  }
  const LipmStabilizerConfig& config() const { return c_; }

  /// One control period. `zmpMeas` may be null (no ZMP: nothing touches). `support` is the current support
  /// region; when empty no clamp is applied.
  template <int N>
  const LipmStabilizerOutput& update(const Vec3& comRef, const Vec3& comVelRef, const Vec3& zmpRef, const Vec3& com,
                                     const Vec3& comVel, const Vec3* zmpMeas, SupportPolygon<N>& support) {
    if (!initialized_ || !comVel.allFinite()) {
      vf_ = comVel.allFinite() ? comVel : comVelRef;
      initialized_ = true;
    } else {
      const double a = 1.0 - std::exp(-2.0 * M_PI * c_.comVelocityCutoffHz * c_.dt);
      vf_ += a * (comVel - vf_);
    }
    out_.filteredComVelocity = vf_;
    out_.measuredZmpValid = zmpMeas != nullptr && zmpMeas->allFinite();
    Vec3 p = zmpRef;
    for (int i = 0; i < 2; ++i) {
      double d = c_.k1 * (comRef[i] - com[i]) + c_.k2 * (comVelRef[i] - vf_[i]);
      if (out_.measuredZmpValid) d += c_.k3 * (zmpRef[i] - (*zmpMeas)[i]);
      if (!std::isfinite(d)) d = 0.0;  // a NaN input must not reach the distributor
      p[i] += d;
    }
    const Vec3 dp = p - zmpRef;
    const double n = std::hypot(dp.x(), dp.y());
    out_.boundedCorrection = n > c_.maxCorrection;
    if (out_.boundedCorrection) p.head<2>() = zmpRef.head<2>() + dp.head<2>() * (c_.maxCorrection / n);
    out_.clampedToSupport = false;
    if (!support.empty()) {
      double x = p.x(), y = p.y();
      support.project(x, y, c_.supportMargin);
      out_.clampedToSupport = std::abs(x - p.x()) > 1e-12 || std::abs(y - p.y()) > 1e-12;
      p.x() = x;
      p.y() = y;
    }
    out_.modifiedZmp = p;
    return out_;
  }

 private:
  LipmStabilizerConfig c_;
  LipmStabilizerOutput out_;
  Vec3 vf_ = Vec3::Zero();
  bool initialized_ = false;
};

}  // namespace dmc
