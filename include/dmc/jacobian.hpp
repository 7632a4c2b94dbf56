// Joint and frame Jacobians, and the drift term Jdot*v.
#pragma once

#include <dmc/forward_kinematics.hpp>

namespace dmc {

namespace detail {
/// World-origin twist of the k-th subspace column of body b.
inline Motion worldColumn(const Model& m, const Data& d, Index b, int k) {
  return d.oMi[b].act(jointSubspaceColumn(m, b, k));
}
}  // namespace detail

/// Placements and data.J: every joint's motion-subspace columns as twists at the world origin.
inline void computeJointJacobians(const Model& m, Data& d, ConstVecRef q) {
  DMC_CHECK_ARGUMENT_SIZE(q.size(), m.nq, "computeJointJacobians: q");
  for (Index b = 0; b < m.nbodies; ++b) {
    detail::updateBodyPlacement(m, d.liMi, d.oMi, b, q);
    const int i = m.idxV[b];
    const SE3& O = d.oMi[b];
    if (m.jointType[b] == JointType::Revolute) {  // [p x w; w], w the world axis
      const Vec3 w = m.jointAxisKind[b] < 3 ? Vec3(m.jointAxisSign[b] * O.R.col(m.jointAxisKind[b]))
                                            : Vec3(O.R * m.jointAxis[b]);
      d.J.block<3, 1>(0, i) = O.p.cross(w);
      d.J.block<3, 1>(3, i) = w;
    } else {
      for (int k = 0; k < m.jointNv[b]; ++k) d.J.col(i + k) = detail::worldColumn(m, d, b, k).toVector();
    }
  }
}

/// Jacobian of a frame (after computeJointJacobians): J * v is frameVelocity(frame, rf).
/// J must be 6 x nv; columns of joints that do not move the frame are zero.
template <class Mat>
inline void getFrameJacobian(const Model& m, Data& d, Index frame, ReferenceFrame rf, Eigen::MatrixBase<Mat>& J) {
  DMC_CHECK_ARGUMENT_SIZE(J.rows(), 6, "getFrameJacobian: J rows");
  DMC_CHECK_ARGUMENT_SIZE(J.cols(), m.nv, "getFrameJacobian: J columns");
  DMC_CHECK_ARGUMENT_INDEX(frame, m.frames.size(), "getFrameJacobian: frame");
  const Frame& f = m.frames[frame];
  const SE3& oMf = updateFramePlacement(m, d, frame);
  J.derived().setZero();
  for (Index b = f.body; b >= 0; b = m.parent[b]) {
    for (int k = 0; k < m.jointNv[b]; ++k) {
      const int c = m.idxV[b] + k;
      const Vec3 w = d.J.template block<3, 1>(3, c);
      const Vec3 vo = d.J.template block<3, 1>(0, c);
      switch (rf) {
        case ReferenceFrame::World:
          J.col(c) = d.J.col(c);
          break;
        case ReferenceFrame::WorldAligned:
          J.template block<3, 1>(0, c) = vo + w.cross(oMf.p);
          J.template block<3, 1>(3, c) = w;
          break;
        case ReferenceFrame::Local:
          J.template block<3, 1>(0, c) = oMf.R.transpose() * (vo + w.cross(oMf.p));
          J.template block<3, 1>(3, c) = oMf.R.transpose() * w;
          break;
      }
    }
  }
}

template <class Mat>
inline void getFrameJacobian(const Model& m, Data& d, Index frame, ReferenceFrame rf, Eigen::MatrixBase<Mat>&& J) {
  getFrameJacobian(m, d, frame, rf, J);
}

/// Jacobian of a frame from scratch.
template <class Mat>
inline void computeFrameJacobian(const Model& m, Data& d, ConstVecRef q, Index frame, ReferenceFrame rf,
                                 Eigen::MatrixBase<Mat>& J) {
  DMC_CHECK_ARGUMENT_SIZE(q.size(), m.nq, "computeFrameJacobian: q");
  computeJointJacobians(m, d, q);
  getFrameJacobian(m, d, frame, rf, J);
}

/// Jdot * v of a frame: d/dt(J_rf(q)) v at qdd = 0, so that the frame acceleration in `rf` is
/// J_rf qdd + Jdot v. For WorldAligned this is the classical acceleration [p-ddot; w-dot] in world axes.
/// Runs forwardKinematics(q, v, 0) into data (data.a is overwritten).
inline Motion frameJdotV(const Model& m, Data& d, ConstVecRef q, ConstVecRef v, Index frame, ReferenceFrame rf) {
  DMC_CHECK_ARGUMENT_SIZE(q.size(), m.nq, "frameJdotV: q");
  DMC_CHECK_ARGUMENT_SIZE(v.size(), m.nv, "frameJdotV: v");
  detail::forwardPass<detail::Accel::Zero>(m, d, q, &v, nullptr);
  if (rf == ReferenceFrame::WorldAligned) return frameClassicalAcceleration(m, d, frame, rf);
  return frameAcceleration(m, d, frame, rf);
}

}  // namespace dmc
