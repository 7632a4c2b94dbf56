// The contact wrench cone of a rectangular contact (Fukazawa et al., eqs. 5 and 12; Caron et al. 2015 for
// the CoP and torsion rows): the linear limits a^T w <= d on a contact wrench w = [f; n] in the contact's
// own frame (z: the normal, into the robot; n about the frame origin),
//
//   f_min <= f_z <= f_max,  |f_x|, |f_y| <= mu f_z  (friction pyramid),
//   |n_x| <= hy f_z, |n_y| <= hx f_z  (CoP inside the rectangle),   |n_z| <= mu min(hx, hy) f_z  (torsion),
//
// with hx, hy the rectangle's half sides. The one home of these rows: the contact-wrench estimator
// (what the environment can at most do) and the distribution (what a planned contact may carry) both build
// their inequality rows from it, and the distribution's fallback clips into the same bounds.
#pragma once

#include "spatial.hpp"

#include <algorithm>

namespace dmc {

struct ContactWrenchCone {
  double friction = 0.5;  ///< mu, Coulomb coefficient of the pyramid
  double sizeX = 0.1;     ///< rectangle's full side along the contact frame's x, m
  double sizeY = 0.1;     ///< along y, m
  double fzMin = 0.0;     ///< N, >= 0 (the environment only pushes)
  double fzMax = 5000.0;  ///< N

  static constexpr int kRows = 12;

  /// |n_z| <= mu min(hx, hy) f_z: a conservative torsion bound (the exact one depends on the pressure).
  double torsionCoefficient() const { return friction * std::min(0.5 * sizeX, 0.5 * sizeY); }

  /// Calls row(a, d) for each of the kRows rows a^T w <= d, in this order: f_z >= f_min, f_z <= f_max,
  /// the four friction rows (+-f_x, +-f_y), the four CoP rows (+-n_x, +-n_y), the two torsion rows.
  /// The right side of the first row is -f_min (the estimator's f_min = 0 gives -0.0: the same number).
  template <class Row>
  void forEachRow(Row&& row) const {
    const double mu = friction, hx = 0.5 * sizeX, hy = 0.5 * sizeY, mt = torsionCoefficient();
    Vec6 a;
    a << 0, 0, -1, 0, 0, 0;   row(a, -fzMin);  // f_z >= f_min
    a << 0, 0, 1, 0, 0, 0;    row(a, fzMax);   // f_z <= f_max
    a << 1, 0, -mu, 0, 0, 0;  row(a, 0.0);     // |f_x| <= mu f_z
    a << -1, 0, -mu, 0, 0, 0; row(a, 0.0);
    a << 0, 1, -mu, 0, 0, 0;  row(a, 0.0);     // |f_y| <= mu f_z
    a << 0, -1, -mu, 0, 0, 0; row(a, 0.0);
    a << 0, 0, -hy, 1, 0, 0;  row(a, 0.0);     // CoP y = n_x / f_z in [-hy, hy]
    a << 0, 0, -hy, -1, 0, 0; row(a, 0.0);
    a << 0, 0, -hx, 0, 1, 0;  row(a, 0.0);     // CoP x = -n_y / f_z in [-hx, hx]
    a << 0, 0, -hx, 0, -1, 0; row(a, 0.0);
    a << 0, 0, -mt, 0, 0, 1;  row(a, 0.0);     // torsion
    a << 0, 0, -mt, 0, 0, -1; row(a, 0.0);
  }

  /// `w` moved into the cone component by component: f_z into [max(0, f_min), f_max] (where f_min > f_max,
  /// f_max wins: the limit a breaking contact must not exceed), then f_x, f_y, n_x, n_y, n_z into the
  /// bounds that this f_z allows.
  Vec6 clip(Vec6 w) const {
    const double fz = std::clamp(w[2], std::min(std::max(0.0, fzMin), fzMax), fzMax);
    auto within = [](double v, double bound) { return std::clamp(v, -bound, bound); };
    w[0] = within(w[0], friction * fz);             // friction pyramid
    w[1] = within(w[1], friction * fz);
    w[2] = fz;
    w[3] = within(w[3], 0.5 * sizeY * fz);          // CoP y = n_x / f_z in [-hy, hy]
    w[4] = within(w[4], 0.5 * sizeX * fz);          // CoP x = -n_y / f_z in [-hx, hx]
    w[5] = within(w[5], torsionCoefficient() * fz);  // torsion
    return w;
  }
};

}  // namespace dmc
