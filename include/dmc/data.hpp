// Data: every buffer the algorithms use, sized once from a Model. After construction no algorithm
// allocates. One Data per thread; a Data is only valid with the Model it was built from.
#pragma once

#include <dmc/model.hpp>

#include <vector>

namespace dmc {

struct Data {
  explicit Data(const Model& m)
      : liMi(m.nbodies), oMi(m.nbodies), v(m.nbodies), a(m.nbodies), f(m.nbodies),
        oYcrb(m.nbodies), subtreeMass(m.nbodies, 0.0), subtreeFirstMoment(m.nbodies, Vec3::Zero()),
        oMf(m.frames.size()),
        J(Mat6X::Zero(6, m.nv)), Fcrb(Mat6X::Zero(6, m.nv)), M(MatX::Zero(m.nv, m.nv)),
        tau(VecX::Zero(m.nv)), g(VecX::Zero(m.nv)), Jcom(Mat3X::Zero(3, m.nv)) {}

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
};

}  // namespace dmc
