// Forward kinematics: body placements, twists and spatial accelerations; frame placements, velocities and
// accelerations.
#pragma once

#include <dmc/data.hpp>
#include <dmc/joint.hpp>

namespace dmc {

using ConstVecRef = const Eigen::Ref<const VecX>&;

/// Placements: data.liMi, data.oMi.
inline void forwardKinematics(const Model& m, Data& d, ConstVecRef q) {
  for (Index b = 0; b < m.nbodies; ++b) {
    detail::updateBodyPlacement(m, d.liMi, d.oMi, b, q);
  }
}

/// Placements and body twists data.v.
inline void forwardKinematics(const Model& m, Data& d, ConstVecRef q, ConstVecRef v) {
  for (Index b = 0; b < m.nbodies; ++b) {
    detail::updateBodyPlacement(m, d.liMi, d.oMi, b, q);
    const Index p = m.parent[b];
    const Motion vj = detail::jointMotion(m, b, v);
    if (p >= 0) {
      d.v[b] = d.liMi[b].actInv(d.v[p]) + vj;
    } else {
      d.v[b] = vj;
    }
  }
}

/// Placements, twists and spatial accelerations data.a (no gravity; body frame).
inline void forwardKinematics(const Model& m, Data& d, ConstVecRef q, ConstVecRef v, ConstVecRef a) {
  for (Index b = 0; b < m.nbodies; ++b) {
    detail::updateBodyPlacement(m, d.liMi, d.oMi, b, q);
    const Index p = m.parent[b];
    const Motion vj = detail::jointMotion(m, b, v);
    const Motion aj = detail::jointMotion(m, b, a);
    if (p >= 0) {
      d.v[b] = d.liMi[b].actInv(d.v[p]) + vj;
      d.a[b] = d.liMi[b].actInv(d.a[p]) + aj + d.v[b].cross(vj);
    } else {
      d.v[b] = vj;
      d.a[b] = aj;  // free flyer: vj x vj = 0
    }
  }
}

/// data.oMf for every frame (after any forwardKinematics).
inline void updateFramePlacements(const Model& m, Data& d) {
  for (std::size_t i = 0; i < m.frames.size(); ++i) d.oMf[i] = d.oMi[m.frames[i].body] * m.frames[i].placement;
}

/// World placement of one frame (after any forwardKinematics); also stores it in data.oMf.
inline const SE3& updateFramePlacement(const Model& m, Data& d, Index frame) {
  const Frame& f = m.frames[frame];
  d.oMf[frame] = d.oMi[f.body] * f.placement;
  return d.oMf[frame];
}

namespace detail {
/// Re-express a twist or acceleration given in frame F (F's axes, at F's origin) in `rf`.
inline Motion expressMotion(const SE3& oMf, const Motion& local, ReferenceFrame rf) {
  switch (rf) {
    case ReferenceFrame::Local: return local;
    case ReferenceFrame::WorldAligned: return {oMf.R * local.lin, oMf.R * local.ang};
    case ReferenceFrame::World: return oMf.act(local);
  }
  return local;
}
}  // namespace detail

/// Twist of a frame (after forwardKinematics with v).
inline Motion frameVelocity(const Model& m, Data& d, Index frame, ReferenceFrame rf = ReferenceFrame::Local) {
  const Frame& f = m.frames[frame];
  const Motion local = f.placement.actInv(d.v[f.body]);
  return detail::expressMotion(updateFramePlacement(m, d, frame), local, rf);
}

/// Spatial acceleration of a frame (after forwardKinematics with v and a): the time derivative of the frame
/// twist expressed in `rf` (for Local: the body acceleration; for World: the spatial acceleration).
inline Motion frameAcceleration(const Model& m, Data& d, Index frame, ReferenceFrame rf = ReferenceFrame::Local) {
  const Frame& f = m.frames[frame];
  const Motion local = f.placement.actInv(d.a[f.body]);
  return detail::expressMotion(updateFramePlacement(m, d, frame), local, rf);
}

/// Classical acceleration of a frame: [p-ddot of its origin; w-dot], in F's axes (Local) or world axes
/// (WorldAligned, World); after forwardKinematics with v and a.
inline Motion frameClassicalAcceleration(const Model& m, Data& d, Index frame,
                                         ReferenceFrame rf = ReferenceFrame::Local) {
  const Frame& f = m.frames[frame];
  const Motion vl = f.placement.actInv(d.v[f.body]);
  Motion al = f.placement.actInv(d.a[f.body]);
  al.lin += vl.ang.cross(vl.lin);
  const SE3& oMf = updateFramePlacement(m, d, frame);
  if (rf == ReferenceFrame::Local) return al;
  return {oMf.R * al.lin, oMf.R * al.ang};
}

}  // namespace dmc
