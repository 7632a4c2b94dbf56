// Test helpers for the Simbody side.
#pragma once

#include "test_support.hpp"

#include "plant.hpp"
#include "state_map.hpp"

namespace dmc::test {

/// Simbody's mass matrix of the plant's tree at its state (realized to Position) in dmc coordinates at q:
/// T^T M T, T the map of dmc velocities to Simbody's u. Without the rotors (Simbody does not model them).
inline MatX simbodyMassMatrixInDmc(const sim::Plant& p, const Model& m, const VecX& q) {
  const SimTK::State& s = p.state();
  p.tree().system.realize(s, SimTK::Stage::Position);
  SimTK::Matrix Ms;
  p.tree().matter.calcM(s, Ms);
  MatX M(Ms.nrow(), Ms.ncol());
  for (int i = 0; i < Ms.nrow(); ++i)
    for (int j = 0; j < Ms.ncol(); ++j) M(i, j) = Ms(i, j);
  const MatX T = sim::StateMap(m, p.tree()).velocityMap(q, s);
  return T.transpose() * M * T;
}

/// Nothing to touch: no ground, no table.
inline sim::SceneParams emptyScene() {
  sim::SceneParams s;
  s.ground = false;
  s.table.enabled = false;
  return s;
}

}  // namespace dmc::test
