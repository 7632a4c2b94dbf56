// Centre of mass, its velocity and its Jacobian (world frame).
#pragma once

#include <dmc/jacobian.hpp>

namespace dmc {

namespace detail {
/// Backward accumulation of subtree mass and first moment (world) from data.oMi.
inline void accumulateSubtreeMass(const Model& m, Data& d) {
  for (Index b = m.nbodies - 1; b >= 0; --b) {
    d.subtreeMass[b] += m.inertia[b].mass;
    d.subtreeFirstMoment[b] += m.inertia[b].mass * d.oMi[b].act(m.inertia[b].com);
    const Index p = m.parent[b];
    if (p >= 0) {
      d.subtreeMass[p] += d.subtreeMass[b];
      d.subtreeFirstMoment[p] += d.subtreeFirstMoment[b];
    }
  }
}
inline void clearSubtreeMass(Data& d) {
  for (std::size_t b = 0; b < d.subtreeMass.size(); ++b) {
    d.subtreeMass[b] = 0.0;
    d.subtreeFirstMoment[b].setZero();
  }
}
}  // namespace detail

/// data.com (and placements).
inline const Vec3& centerOfMass(const Model& m, Data& d, ConstVecRef q) {
  DMC_CHECK_ARGUMENT_SIZE(q.size(), m.nq, "centerOfMass: q");
  forwardKinematics(m, d, q);
  detail::clearSubtreeMass(d);
  detail::accumulateSubtreeMass(m, d);
  d.com = d.subtreeFirstMoment[0] / d.subtreeMass[0];
  return d.com;
}

/// data.com and data.vcom (and placements, twists).
inline const Vec3& centerOfMass(const Model& m, Data& d, ConstVecRef q, ConstVecRef v) {
  DMC_CHECK_ARGUMENT_SIZE(q.size(), m.nq, "centerOfMass: q");
  DMC_CHECK_ARGUMENT_SIZE(v.size(), m.nv, "centerOfMass: v");
  forwardKinematics(m, d, q, v);
  detail::clearSubtreeMass(d);
  detail::accumulateSubtreeMass(m, d);
  d.com = d.subtreeFirstMoment[0] / d.subtreeMass[0];
  Vec3 p = Vec3::Zero();  // linear momentum
  for (Index b = 0; b < m.nbodies; ++b) {
    const Inertia& I = m.inertia[b];
    p += I.mass * (d.oMi[b].R * (d.v[b].lin + d.v[b].ang.cross(I.com)));
  }
  d.vcom = p / d.subtreeMass[0];
  return d.com;
}

/// data.Jcom (3 x nv) and data.com; also computes data.J.
inline const Mat3X& jacobianCenterOfMass(const Model& m, Data& d, ConstVecRef q) {
  DMC_CHECK_ARGUMENT_SIZE(q.size(), m.nq, "jacobianCenterOfMass: q");
  computeJointJacobians(m, d, q);
  detail::clearSubtreeMass(d);
  detail::accumulateSubtreeMass(m, d);
  const double M = d.subtreeMass[0];
  d.com = d.subtreeFirstMoment[0] / M;
  for (Index b = 0; b < m.nbodies; ++b) {
    const double ms = d.subtreeMass[b];
    const Vec3 cs = d.subtreeFirstMoment[b] / ms;
    for (int k = 0; k < m.jointNv[b]; ++k) {
      const int c = m.idxV[b] + k;
      const Vec3 vo = d.J.block<3, 1>(0, c), w = d.J.block<3, 1>(3, c);
      d.Jcom.col(c) = (ms / M) * (vo + w.cross(cs));
    }
  }
  return d.Jcom;
}

}  // namespace dmc
