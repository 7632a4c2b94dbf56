// Joint motion models used by every algorithm: placement, motion subspace and their products.
#pragma once

#include <dmc/model.hpp>

#include <vector>

namespace dmc::detail {

/// Placement of body b in its parent body (root: in the world) for configuration q.
template <class VecQ>
inline SE3 jointTransform(const Model& m, Index b, const VecQ& q) {
  const SE3& X = m.jointPlacement[b];
  switch (m.jointType[b]) {
    case JointType::Revolute: {
      const Mat3 R = axisRotation(m.jointAxis[b], q[m.idxQ[b]]);
      return {X.R * R, X.p};
    }
    case JointType::Prismatic:
      return {X.R, X.p + X.R * (m.jointAxis[b] * q[m.idxQ[b]])};
    case JointType::FreeFlyer: {
      const int i = m.idxQ[b];
      const Quat Q(q[i + 6], q[i + 3], q[i + 4], q[i + 5]);  // Eigen ctor order is (w, x, y, z)
      return {Q.normalized().toRotationMatrix(), Vec3(q[i], q[i + 1], q[i + 2])};
    }
    case JointType::Fixed:
      break;
  }
  return m.rootPlacement;
}

/// Joint twist S(b) * qd in the body frame (free flyer: the 6 velocity coordinates themselves).
template <class VecV>
inline Motion jointMotion(const Model& m, Index b, const VecV& qd) {
  const int i = m.idxV[b];
  switch (m.jointType[b]) {
    case JointType::Revolute: return {Vec3::Zero(), m.jointAxis[b] * qd[i]};
    case JointType::Prismatic: return {m.jointAxis[b] * qd[i], Vec3::Zero()};
    case JointType::FreeFlyer:
      return {Vec3(qd[i], qd[i + 1], qd[i + 2]), Vec3(qd[i + 3], qd[i + 4], qd[i + 5])};
    case JointType::Fixed: break;
  }
  return {};
}

/// Column k (0 <= k < jointNv) of the motion subspace of body b, in the body frame.
inline Motion jointSubspaceColumn(const Model& m, Index b, int k) {
  switch (m.jointType[b]) {
    case JointType::Revolute: return {Vec3::Zero(), m.jointAxis[b]};
    case JointType::Prismatic: return {m.jointAxis[b], Vec3::Zero()};
    case JointType::FreeFlyer: {
      Motion s;
      if (k < 3) s.lin[k] = 1.0; else s.ang[k - 3] = 1.0;
      return s;
    }
    case JointType::Fixed: break;
  }
  return {};
}

/// S(b)^T f: the joint-space projection of a body-frame wrench, written into out[idxV..].
template <class VecOut>
inline void jointProjectForce(const Model& m, Index b, const Force& f, VecOut& out) {
  const int i = m.idxV[b];
  switch (m.jointType[b]) {
    case JointType::Revolute: out[i] = m.jointAxis[b].dot(f.ang); break;
    case JointType::Prismatic: out[i] = m.jointAxis[b].dot(f.lin); break;
    case JointType::FreeFlyer:
      for (int k = 0; k < 3; ++k) { out[i + k] = f.lin[k]; out[i + 3 + k] = f.ang[k]; }
      break;
    case JointType::Fixed: break;
  }
}

/// One past the last velocity index of the subtree of body b.
inline int subtreeVelocityEnd(const Model& m, Index b) {
  const Index e = m.subtreeEnd[b];
  return e < m.nbodies ? m.idxV[e] : m.nv;
}

/// out = A * R_k(angle) for a rotation about coordinate axis K, by mixing two columns of A (out may be A).
template <int K>
inline void rotateColumnsAbout(const Mat3& A, double c, double s, Mat3& out) {
  constexpr int i = (K + 1) % 3, j = (K + 2) % 3;
  const Vec3 ai = A.col(i), aj = A.col(j);
  out.col(K) = A.col(K);
  out.col(i) = c * ai + s * aj;
  out.col(j) = c * aj - s * ai;
}
/// The same for an axis k known at run time. Each axis is its own instantiation: with k a variable the
/// columns were addressed at run time and the compiler kept the function out of line (the placements of
/// dmc_jaxon took 0.90 us against 0.77 now, bench_dynamics ForwardKinematicsQ); the arithmetic is the same.
inline void rotateColumns(const Mat3& A, int k, double c, double s, Mat3& out) {
  switch (k) {
    case 0: rotateColumnsAbout<0>(A, c, s, out); return;
    case 1: rotateColumnsAbout<1>(A, c, s, out); return;
    default: rotateColumnsAbout<2>(A, c, s, out); return;
  }
}

/// Placement of body b in its parent (liMi) and in the world (oMi), exploiting axis-aligned joints and
/// pure-translation placements (the common case in humanoid descriptions).
template <class VecQ>
inline void updateBodyPlacement(const Model& m, std::vector<SE3>& liMi, std::vector<SE3>& oMi, Index b,
                                const VecQ& q) {
  const Index p = m.parent[b];
  SE3& L = liMi[b];
  SE3& O = oMi[b];
  const int kind = m.jointAxisKind[b];
  if (p >= 0 && kind < 3 && m.jointType[b] == JointType::Revolute) {
    const SE3& X = m.jointPlacement[b];
    const double th = m.jointAxisSign[b] * q[m.idxQ[b]];
    const double c = std::cos(th), s = std::sin(th);
    const SE3& P = oMi[p];
    L.p = X.p;
    O.p.noalias() = P.R * X.p;
    O.p += P.p;
    if (m.jointPlacementIsTranslation[b]) {
      L.R.setIdentity();
      rotateColumns(L.R, kind, c, s, L.R);
      rotateColumns(P.R, kind, c, s, O.R);
    } else {
      rotateColumns(X.R, kind, c, s, L.R);
      O.R.noalias() = P.R * L.R;
    }
    return;
  }
  L = jointTransform(m, b, q);
  O = p >= 0 ? oMi[p] * L : L;
}

}  // namespace dmc::detail
