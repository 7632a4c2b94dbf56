// Multi-contact ZMP (Fukazawa et al., eq. 1): the point p on the horizontal plane z = h about which the
// moments of all contact wrenches, sensed and estimated alike, have no horizontal component:
//
//   sum_k (p_k - p) x f_k + n_k = [0, 0, n_z]^T.
//
// With F = sum f_k and N = sum (p_k x f_k + n_k) (the total moment about the world origin):
//   p_x = (h F_x - N_y) / F_z,   p_y = (N_x + h F_y) / F_z.
// It exists only while the contacts push (F_z > 0); callers pass a threshold below which they get no ZMP.
#pragma once

#include "spatial.hpp"

#include <cmath>

namespace dmc {

/// A contact wrench in world axes: force f and moment n about the point p.
struct PointWrench {
  Vec3 p = Vec3::Zero();
  Vec3 f = Vec3::Zero();
  Vec3 n = Vec3::Zero();
};

/// Accumulates wrenches about the world origin; then gives the ZMP on any plane.
struct ZmpAccumulator {
  Vec3 force = Vec3::Zero();
  Vec3 moment = Vec3::Zero();  ///< about the world origin

  void clear() { force.setZero(); moment.setZero(); }
  void add(const Vec3& p, const Vec3& f, const Vec3& n) {
    force += f;
    moment += p.cross(f) + n;
  }
  void add(const PointWrench& w) { add(w.p, w.f, w.n); }

  /// The ZMP on the plane z = h. Returns false (and leaves `zmp` alone) when the total normal force is
  /// below `minNormalForce` (> 0) or anything is not finite: there is no ZMP in the air.
  bool zmp(double h, double minNormalForce, Vec3& zmp, double* nz = nullptr) const {
    if (!(force.z() >= minNormalForce) || !(minNormalForce > 0.0) || !force.allFinite() || !moment.allFinite() ||
        !std::isfinite(h))
      return false;
    const Vec3 p((h * force.x() - moment.y()) / force.z(), (moment.x() + h * force.y()) / force.z(), h);
    if (nz) *nz = moment.z() - (p.x() * force.y() - p.y() * force.x());
    zmp = p;
    return true;
  }
};

/// The paper's rule for the ZMP height (section III-A), generalized: the mean height of the reference
/// contacts that touch now (both thighs: their midpoint; one: that one), else `fallback`.
inline double zmpHeight(const double* heights, const bool* touching, int n, double fallback) {
  double sum = 0.0;
  int k = 0;
  for (int i = 0; i < n; ++i)
    if (touching[i]) { sum += heights[i]; ++k; }
  return k > 0 ? sum / k : fallback;
}

}  // namespace dmc
