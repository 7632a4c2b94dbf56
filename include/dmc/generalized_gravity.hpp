// Generalized gravity g(q): the joint forces that hold the robot still against gravity.
#pragma once

#include <dmc/center_of_mass.hpp>

namespace dmc {

/// data.g; also placements, data.J and subtree masses.
inline const VecX& computeGeneralizedGravity(const Model& m, Data& d, ConstVecRef q) {
  DMC_CHECK_ARGUMENT_SIZE(q.size(), m.nq, "computeGeneralizedGravity: q");
  computeJointJacobians(m, d, q);
  detail::clearSubtreeMass(d);
  detail::accumulateSubtreeMass(m, d);
  const Vec3& gv = m.gravity;
  for (Index b = 0; b < m.nbodies; ++b) {
    // Gravity wrench on the subtree at the world origin: [m g; h x g]; g(q) = -J^T of it.
    const Vec3 f = d.subtreeMass[b] * gv;
    const Vec3 n = d.subtreeFirstMoment[b].cross(gv);
    for (int k = 0; k < m.jointNv[b]; ++k) {
      const int c = m.idxV[b] + k;
      d.g[c] = -(d.J.block<3, 1>(0, c).dot(f) + d.J.block<3, 1>(3, c).dot(n));
    }
  }
  return d.g;
}

}  // namespace dmc
