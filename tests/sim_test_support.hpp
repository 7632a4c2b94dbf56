// Test helpers for the Simbody side.
#pragma once

#include "test_support.hpp"

#include "plant.hpp"
#include "posture.hpp"
#include "state_map.hpp"

#include <memory>
#include <string>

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

/// m with a second, unsensed contact `added` on the body of contact `name`: the same surface, its frame
/// `offset` m along that contact's x axis (a sphere counts towards the nearer of the two frames).
inline Model withSecondContact(const Model& m, const std::string& name, const std::string& added, double offset) {
  Model two = m;
  const ContactSurface& original = two.contacts[two.contactId(name)];
  Frame frame = two.frames[original.frame];
  frame.name = added;
  frame.placement.p += offset * frame.placement.R.col(0);
  ContactSurface c = original;
  two.frames.push_back(frame);
  c.name = added;
  c.frame = static_cast<Index>(two.frames.size() - 1);
  c.sensor = kInvalidIndex;
  two.contacts.push_back(c);
  return two;
}

/// The robot dropped onto the table of `scene` in its sitting posture, joints locked, 0.5 s later.
inline std::unique_ptr<sim::Plant> settledSitting(const Model& m, const std::string& urdf, const sim::SceneParams& scene) {
  auto p = std::make_unique<sim::Plant>(m, urdf, scene, 5e-4);
  p->setState(sim::sittingConfiguration(m, scene.table), VecX::Zero(m.nv));
  p->lockJoints(true);
  for (int k = 0; k < 1000; ++k) p->advance();
  return p;
}

/// Nothing to touch: no ground, no table.
inline sim::SceneParams emptyScene() {
  sim::SceneParams s;
  s.ground = false;
  s.table.enabled = false;
  return s;
}

}  // namespace dmc::test
