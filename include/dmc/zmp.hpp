// Multi-contact ZMP (Fukazawa et al., eq. 1): the point p on the horizontal plane z = h about which the
// moments of all contact wrenches, sensed and estimated alike, have no horizontal component:
//
//   sum_k (p_k - p) x f_k + n_k = [0, 0, n_z]^T.
//
// With F = sum f_k and N = sum (p_k x f_k + n_k) (the total moment about the world origin):
//   p_x = (h F_x - N_y) / F_z,   p_y = (N_x + h F_y) / F_z.
// It exists only while the contacts push (F_z > 0); callers pass a threshold below which they get no ZMP.
// The plane's height h follows the paper's rule, zmpPlaneHeight.
#pragma once

#include "data.hpp"
#include "spatial.hpp"

#include <cmath>
#include <vector>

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

/// The height of the ZMP plane, the paper's rule (section III-A): the mean height of the touching unsensed
/// contacts (both thighs: their midpoint; one: that one), else of the touching sensed ones, else the ground
/// (0). A non-empty `contacts` (model.contacts indices) overrides the rule: the mean height of those of them
/// that touch (the rule still decides when none does). `touching(k)` (k: a model.contacts index, as
/// std::size_t) says whether contact k touches; the heights are the z of the contact frames in `d.oMf`
/// (updateFramePlacements of the configuration whose contacts count). Sums in model.contacts order (the
/// override: in its own order). No allocation.
template <class Touching>
double zmpPlaneHeight(const Model& m, const Data& d, Touching&& touching, const std::vector<int>& contacts = {}) {
  double unsensed = 0.0, sensed = 0.0;
  int nUnsensed = 0, nSensed = 0;
  for (std::size_t k = 0; k < m.contacts.size(); ++k) {
    if (!touching(k)) continue;
    const double z = d.oMf[m.contacts[k].frame].p.z();
    if (m.contacts[k].sensed()) { sensed += z; ++nSensed; }
    else { unsensed += z; ++nUnsensed; }
  }
  double h = nUnsensed ? unsensed / nUnsensed : nSensed ? sensed / nSensed : 0.0;
  double sum = 0.0;
  int n = 0;
  for (int k : contacts)
    if (touching(static_cast<std::size_t>(k))) { sum += d.oMf[m.contacts[k].frame].p.z(); ++n; }
  if (n) h = sum / n;
  return h;
}

}  // namespace dmc
