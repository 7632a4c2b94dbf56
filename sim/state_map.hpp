// Maps dmc configurations and velocities to a Simbody tree built by buildSimbodyTree, and back.
//
// dmc free flyer: q = [p, quat (x, y, z, w)], v = [v_local; w_local] (root frame). Simbody Free mobilizer:
// u = [w; v] in ground. Joints map one to one by name.
#pragma once

#include "urdf_simbody.hpp"

#include <dmc/model.hpp>

#include <stdexcept>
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

/// Eigen views of a Simbody vector's storage. Simbody's element access (Vector::operator[]) is an
/// out-of-line call per element; the plant's per-step loops read and write whole vectors through these.
/// The state's q, u and their derivatives, and every Vector the plant owns, are contiguous.
inline Eigen::Map<VecX> view(SimTK::Vector& v) {
  if (!v.hasContiguousData()) throw std::logic_error("view: a Simbody vector without contiguous storage");
  return {v.updContiguousScalarData(), v.size()};
}
inline Eigen::Map<const VecX> view(const SimTK::Vector& v) {
  if (!v.hasContiguousData()) throw std::logic_error("view: a Simbody vector without contiguous storage");
  return {v.getContiguousScalarData(), v.size()};
}

/// dst = src, resizing dst if needed (Simbody's own assignment copies element by element).
inline void assign(SimTK::Vector& dst, const SimTK::Vector& src) {
  if (dst.size() != src.size()) dst.resize(src.size());
  view(dst) = view(src);
}

class StateMap {
 public:
  /// The q and u indices are read once from the tree's default state (fixed from the Model stage on:
  /// Simbody's quaternion root, no Euler angles).
  StateMap(const Model& model, const SimbodyTree& tree);

  /// Write q, v (dmc) into the Simbody state's q and u.
  void toSimbody(const VecX& q, const VecX& v, SimTK::State& s) const;
  /// Read the Simbody state into dmc q, v (sized nq, nv).
  void fromSimbody(const SimTK::State& s, VecX& q, VecX& v) const;
  /// T such that u = T v at configuration q (dmc velocity -> Simbody u); generalized forces map as T^T.
  MatX velocityMap(const VecX& q, const SimTK::State& s) const;
  /// Simbody u index of dmc velocity coordinate of body b's joint (free flyer: first of its 6).
  int uIndex(Index b) const { return uIndex_[static_cast<std::size_t>(b)]; }
  int uIndex(Index b, const SimTK::State&) const { return uIndex(b); }
  /// Simbody q index of body b's joint (free flyer: the first of its quaternion's 4, then the position's 3).
  int qIndex(Index b) const { return qIndex_[static_cast<std::size_t>(b)]; }
  /// Body b's mobilized body (a handle cached at construction: the matter subsystem's lookup casts its
  /// subsystem at every call, a few hundred instructions, and the plant asks for handles each step).
  const SimTK::MobilizedBody& mobod(Index b) const { return *mobods_[static_cast<std::size_t>(b)]; }

 private:
  const Model& model_;
  std::vector<const SimTK::MobilizedBody*> mobods_;  ///< per dmc body; the tree owns them, and adds none later
  std::vector<int> qIndex_, uIndex_;  ///< per dmc body
};

}  // namespace dmc::sim
