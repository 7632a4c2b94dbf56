// Composite-rigid-body algorithm: the joint-space mass matrix M(q).
//
// World-frame variant: with every joint column J_k and composite inertia Y_b expressed at the world
// origin, M(r, c) = J_c . (Y_r J_r) for every column r in the subtree of column c (Y_r: composite inertia
// of the body that owns r), so F_r = Y_r J_r is computed once per
// column and never re-transformed while walking up the tree.
#pragma once

#include <dmc/jacobian.hpp>

namespace dmc {

/// data.M (full symmetric), data.J and placements. Only the structurally non-zero entries are written:
/// entries that couple two different branches of the tree stay as Data's constructor set them (zero), so
/// do not write into data.M (copy it).
inline const MatX& crba(const Model& m, Data& d, ConstVecRef q) {
  DMC_CHECK_ARGUMENT_SIZE(q.size(), m.nq, "crba: q");
  computeJointJacobians(m, d, q);
  for (Index b = 0; b < m.nbodies; ++b) d.oYcrb[b] = WorldInertia::fromBody(m.inertia[b], d.oMi[b]);
  const bool ff = m.hasFreeFlyer();
  for (Index b = m.nbodies - 1; b >= 0; --b) {
    const int i = m.idxV[b], n = m.jointNv[b];
    const WorldInertia& Y = d.oYcrb[b];
    for (int c = i; c < i + n; ++c) {  // F_c = Y J_c, written in place (no Vec6 temporaries)
      const Vec3 v = d.J.block<3, 1>(0, c), w = d.J.block<3, 1>(3, c);
      d.Fcrb.block<3, 1>(0, c).noalias() = Y.m * v - Y.h.cross(w);
      d.Fcrb.block<3, 1>(3, c).noalias() = Y.I * w + Y.h.cross(v);
    }
    if (ff && b == 0) break;  // the root's rows are filled below
    // Column block M(i.., i..i+n): rows of this joint and of every joint below it (contiguous in v).
    const int end = detail::subtreeVelocityEnd(m, b);
    for (int c = i; c < i + n; ++c) {
      const Vec6 Jc = d.J.col(c);
      double* Mc = d.M.col(c).data();
      for (int r = c; r < end; ++r) Mc[r] = d.Fcrb.col(r).dot(Jc);  // fixed-size 6-dot, no GEMV overhead
      for (int r = c + 1; r < end; ++r) d.M(c, r) = Mc[r];           // mirror (symmetric)
    }
    const Index p = m.parent[b];
    if (p >= 0) d.oYcrb[p] += Y;
  }
  if (ff) {
    // Free-flyer rows: J_root^T F_r is F_r expressed in the root frame, one wrench transform per column
    // instead of six dot products. Written into the upper triangle (rows 0..5 of every column).
    const SE3& O = d.oMi[0];
    for (int r = 0; r < m.nv; ++r) {
      const Vec3 f = d.Fcrb.block<3, 1>(0, r), n = d.Fcrb.block<3, 1>(3, r);
      d.M.block<3, 1>(0, r).noalias() = O.R.transpose() * f;
      d.M.block<3, 1>(3, r).noalias() = O.R.transpose() * (n - O.p.cross(f));
    }
    for (int c = 0; c < 6; ++c)
      for (int r = c + 1; r < m.nv; ++r) d.M(r, c) = d.M(c, r);
  }
  return d.M;
}

}  // namespace dmc
