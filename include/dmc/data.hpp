// Data: every buffer the algorithms use, sized once from a Model. After construction no algorithm
// allocates. One Data per thread; a Data is only valid with the Model it was built from.
#pragma once

#include <dmc/model.hpp>

#include <stdexcept>
#include <vector>

namespace dmc {

namespace detail {
/// The velocity coordinate that precedes k on the path to the root (-1 at the root): inside a multi-DoF
/// joint the previous coordinate, else the last coordinate of the parent body's joint.
inline void fillParentCoordinates(const Model& m, std::vector<int>& parent) {
  parent.assign(static_cast<std::size_t>(m.nv), -1);
  for (Index b = 0; b < m.nbodies; ++b) {
    const int i = m.idxV[b], n = m.jointNv[b];
    if (n == 0) continue;
    Index p = m.parent[b];
    while (p >= 0 && m.jointNv[p] == 0) p = m.parent[p];  // a fixed joint adds no coordinate
    parent[static_cast<std::size_t>(i)] = p >= 0 ? m.idxV[p] + m.jointNv[p] - 1 : -1;
    // The tree factorization walks ancestors towards lower indices (ModelBuilder orders depth first).
    if (parent[static_cast<std::size_t>(i)] >= i) throw std::logic_error("Data: a joint's coordinates precede its parent's");
    for (int k = 1; k < n; ++k) parent[static_cast<std::size_t>(i + k)] = i + k - 1;
  }
}
}  // namespace detail

/// Each velocity coordinate's proper ancestors in the tree, leaf to root, flattened: coordinate k's are
/// index[start[k]] .. index[start[k + 1] - 1]. The tree factor's walks, listed once: a walk reads the list
/// instead of chasing parents (a chain of dependent loads), and its loops have their bounds up front.
struct CoordinatePaths {
  std::vector<int> start, index;
  int size(int k) const { return start[static_cast<std::size_t>(k) + 1] - start[static_cast<std::size_t>(k)]; }
  const int* begin(int k) const { return index.data() + start[static_cast<std::size_t>(k)]; }
};

namespace detail {
inline void fillCoordinatePaths(const std::vector<int>& parent, CoordinatePaths& paths) {
  paths.start.assign(parent.size() + 1, 0);
  paths.index.clear();
  for (std::size_t k = 0; k < parent.size(); ++k) {
    for (int i = parent[k]; i >= 0; i = parent[static_cast<std::size_t>(i)]) paths.index.push_back(i);
    paths.start[k + 1] = static_cast<int>(paths.index.size());
  }
}
}  // namespace detail

struct Data {
  explicit Data(const Model& m)
      : liMi(m.nbodies), oMi(m.nbodies), v(m.nbodies), a(m.nbodies), f(m.nbodies),
        oYcrb(m.nbodies), subtreeMass(m.nbodies, 0.0), subtreeFirstMoment(m.nbodies, Vec3::Zero()),
        oMf(m.frames.size()),
        J(Mat6X::Zero(6, m.nv)), Fcrb(Mat6X::Zero(6, m.nv)), M(MatX::Zero(m.nv, m.nv)),
        tau(VecX::Zero(m.nv)), g(VecX::Zero(m.nv)), Jcom(Mat3X::Zero(3, m.nv)), Mfactor(MatX::Zero(m.nv, m.nv)) {
    detail::fillParentCoordinates(m, parentV);
    detail::fillCoordinatePaths(parentV, ancestorsV);
  }

  // Per body (body frame unless noted).
  std::vector<SE3> liMi;      ///< body in parent body
  std::vector<SE3> oMi;       ///< body in world
  std::vector<Motion> v;      ///< body twist
  std::vector<Motion> a;      ///< body spatial acceleration (rnea: includes -gravity)
  std::vector<Force> f;       ///< rnea: wrench transmitted by the joint above the body
  std::vector<WorldInertia> oYcrb;  ///< crba: composite inertia of the subtree, world frame
  std::vector<double> subtreeMass;
  std::vector<Vec3> subtreeFirstMoment;  ///< sum m c over the subtree, world frame
  std::vector<SE3> oMf;       ///< frame placements in world (updateFramePlacements)

  Mat6X J;     ///< joint Jacobian columns: twist at the world origin, world axes (computeJointJacobians)
  Mat6X Fcrb;  ///< crba scratch
  MatX M;      ///< joint-space mass matrix (crba), full symmetric
  VecX tau;    ///< rnea result
  VecX g;      ///< generalized gravity
  Vec3 com = Vec3::Zero(), vcom = Vec3::Zero();
  Mat3X Jcom;  ///< CoM Jacobian (world)
  MatX Mfactor;  ///< treeFactor: D (diagonal) and L^T (L(k, i) at (i, k), along the ancestors) of M = L^T D L
  std::vector<int> parentV;  ///< each velocity coordinate's parent coordinate in the tree, -1 at the root
  CoordinatePaths ancestorsV;  ///< each velocity coordinate's ancestors (from parentV)
};

}  // namespace dmc
