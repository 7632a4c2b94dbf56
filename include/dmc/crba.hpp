// Composite-rigid-body algorithm: the joint-space mass matrix M(q).
//
// World-frame variant: with every joint column J_k and composite inertia Y_b expressed at the world
// origin, M(r, c) = J_c . (Y_r J_r) for every column r in the subtree of column c (Y_r: composite inertia
// of the body that owns r), so F_r = Y_r J_r is computed once per
// column and never re-transformed while walking up the tree.
#pragma once

#include <dmc/jacobian.hpp>

namespace dmc {

/// data.M (full symmetric), data.J and placements.
inline const MatX& crba(const Model& m, Data& d, ConstVecRef q) {
  computeJointJacobians(m, d, q);
  for (Index b = 0; b < m.nbodies; ++b) d.oYcrb[b] = WorldInertia::fromBody(m.inertia[b], d.oMi[b]);
  for (Index b = m.nbodies - 1; b >= 0; --b) {
    const int i = m.idxV[b], n = m.jointNv[b];
    const WorldInertia& Y = d.oYcrb[b];
    for (int k = 0; k < n; ++k) {
      const Motion Jk(d.J.block<3, 1>(0, i + k), d.J.block<3, 1>(3, i + k));
      d.Fcrb.col(i + k) = (Y * Jk).toVector();
    }
    // Column block M(i.., i..i+n): rows of this joint and of every joint below it (contiguous in v).
    const int end = detail::subtreeVelocityEnd(m, b);
    d.M.block(i, i, end - i, n).noalias() = d.Fcrb.middleCols(i, end - i).transpose() * d.J.middleCols(i, n);
    const Index p = m.parent[b];
    if (p >= 0) d.oYcrb[p] += Y;
  }
  // Rows outside a subtree are zero (no coupling between branches); mirror the lower triangle.
  for (Index b = 0; b < m.nbodies; ++b) {
    const int i = m.idxV[b], n = m.jointNv[b];
    const int end = detail::subtreeVelocityEnd(m, b);
    d.M.block(end, i, m.nv - end, n).setZero();
  }
  d.M.triangularView<Eigen::StrictlyUpper>() = d.M.transpose();
  return d.M;
}

}  // namespace dmc
