// Kinetic and potential energy.
#pragma once

#include <dmc/center_of_mass.hpp>

namespace dmc {

/// 1/2 v^T M(q) v (runs forwardKinematics(q, v)).
inline double kineticEnergy(const Model& m, Data& d, ConstVecRef q, ConstVecRef v) {
  DMC_CHECK_ARGUMENT_SIZE(q.size(), m.nq, "kineticEnergy: q");
  DMC_CHECK_ARGUMENT_SIZE(v.size(), m.nv, "kineticEnergy: v");
  forwardKinematics(m, d, q, v);
  double T = 0.0;
  for (Index b = 0; b < m.nbodies; ++b) T += 0.5 * (m.inertia[b] * d.v[b]).dot(d.v[b]);
  return T;
}

/// Gravitational potential energy -sum m_b g . c_b (runs forwardKinematics(q)).
inline double potentialEnergy(const Model& m, Data& d, ConstVecRef q) {
  DMC_CHECK_ARGUMENT_SIZE(q.size(), m.nq, "potentialEnergy: q");
  forwardKinematics(m, d, q);
  double V = 0.0;
  for (Index b = 0; b < m.nbodies; ++b) V -= m.inertia[b].mass * m.gravity.dot(d.oMi[b].act(m.inertia[b].com));
  return V;
}

}  // namespace dmc
