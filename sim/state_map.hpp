// Maps dmc configurations and velocities to a Simbody tree built by buildSimbodyTree, and back.
//
// dmc free flyer: q = [p, quat (x, y, z, w)], v = [v_local; w_local] (root frame). Simbody Free mobilizer:
// u = [w; v] in ground. Joints map one to one by name.
#pragma once

#include "urdf_simbody.hpp"

#include <dmc/model.hpp>

#include <vector>

namespace dmc::sim {

inline SimTK::Vec3 toSim(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
inline Vec3 fromSim(const SimTK::Vec3& v) { return {v[0], v[1], v[2]}; }
inline Mat3 fromSim(const SimTK::Rotation& R) {
  Mat3 m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m(i, j) = R[i][j];
  return m;
}
inline SimTK::Transform toSim(const SE3& X) {
  SimTK::Mat33 R;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) R[i][j] = X.R(i, j);
  return SimTK::Transform(SimTK::Rotation(R, true), toSim(Vec3(X.p)));
}

class StateMap {
 public:
  StateMap(const Model& model, const SimbodyTree& tree);

  /// Write q, v (dmc) into the Simbody state's q and u.
  void toSimbody(const VecX& q, const VecX& v, SimTK::State& s) const;
  /// Read the Simbody state into dmc q, v (sized nq, nv).
  void fromSimbody(const SimTK::State& s, VecX& q, VecX& v) const;
  /// T such that u = T v at configuration q (dmc velocity -> Simbody u); generalized forces map as T^T.
  MatX velocityMap(const VecX& q, const SimTK::State& s) const;
  /// Simbody u index of dmc velocity coordinate of body b's joint (free flyer: first of its 6).
  int uIndex(Index b, const SimTK::State& s) const;
  const SimTK::MobilizedBody& mobod(Index b) const { return tree_.matter.getMobilizedBody(mob_[b]); }

 private:
  const Model& model_;
  const SimbodyTree& tree_;
  std::vector<SimTK::MobilizedBodyIndex> mob_;
};

}  // namespace dmc::sim
