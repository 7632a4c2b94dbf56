// Forward kinematics: body placements, twists and spatial accelerations; frame placements, velocities and
// accelerations.
#pragma once

#include <dmc/argument_checks.hpp>
#include <dmc/data.hpp>
#include <dmc/joint.hpp>

namespace dmc {

using ConstVecRef = const Eigen::Ref<const VecX>&;

namespace detail {
enum class Accel { None, Given, Zero };
/// One forward pass: placements always; twists when `v` is given; accelerations as `A` says
/// (Zero: the drift of the joint velocities alone, as used for Jdot v).
template <Accel A>
inline void forwardPass(const Model& m, Data& d, ConstVecRef q, const Eigen::Ref<const VecX>* v,
                        const Eigen::Ref<const VecX>* a) {
  for (Index b = 0; b < m.nbodies; ++b) {
    updateBodyPlacement(m, d.liMi, d.oMi, b, q);
    if (!v) continue;
    const Index p = m.parent[b];
    const Motion vj = jointMotion(m, b, *v);
    d.v[b] = p >= 0 ? d.liMi[b].actInv(d.v[p]) + vj : vj;
    if constexpr (A != Accel::None) {
      Motion acc = p >= 0 ? d.liMi[b].actInv(d.a[p]) + d.v[b].cross(vj) : Motion::Zero();  // root: vj x vj = 0
      if constexpr (A == Accel::Given) acc += jointMotion(m, b, *a);
      d.a[b] = acc;
    }
  }
}
}  // namespace detail

/// Placements: data.liMi, data.oMi.
inline void forwardKinematics(const Model& m, Data& d, ConstVecRef q) {
  DMC_CHECK_ARGUMENT_SIZE(q.size(), m.nq, "forwardKinematics: q");
  detail::forwardPass<detail::Accel::None>(m, d, q, nullptr, nullptr);
}

/// Placements and body twists data.v.
inline void forwardKinematics(const Model& m, Data& d, ConstVecRef q, ConstVecRef v) {
  DMC_CHECK_ARGUMENT_SIZE(q.size(), m.nq, "forwardKinematics: q");
  DMC_CHECK_ARGUMENT_SIZE(v.size(), m.nv, "forwardKinematics: v");
  detail::forwardPass<detail::Accel::None>(m, d, q, &v, nullptr);
}

/// Placements, twists and spatial accelerations data.a (no gravity; body frame).
inline void forwardKinematics(const Model& m, Data& d, ConstVecRef q, ConstVecRef v, ConstVecRef a) {
  DMC_CHECK_ARGUMENT_SIZE(q.size(), m.nq, "forwardKinematics: q");
  DMC_CHECK_ARGUMENT_SIZE(v.size(), m.nv, "forwardKinematics: v");
  DMC_CHECK_ARGUMENT_SIZE(a.size(), m.nv, "forwardKinematics: a");
  detail::forwardPass<detail::Accel::Given>(m, d, q, &v, &a);
}

/// data.oMf for every frame (after any forwardKinematics).
inline void updateFramePlacements(const Model& m, Data& d) {
  for (std::size_t i = 0; i < m.frames.size(); ++i) d.oMf[i] = d.oMi[m.frames[i].body] * m.frames[i].placement;
}

/// World placement of one frame (after any forwardKinematics); also stores it in data.oMf.
inline const SE3& updateFramePlacement(const Model& m, Data& d, Index frame) {
  DMC_CHECK_ARGUMENT_INDEX(frame, m.frames.size(), "updateFramePlacement: frame");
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
  DMC_CHECK_ARGUMENT_INDEX(frame, m.frames.size(), "frameVelocity: frame");
  const Frame& f = m.frames[frame];
  const Motion local = f.placement.actInv(d.v[f.body]);
  return detail::expressMotion(updateFramePlacement(m, d, frame), local, rf);
}

/// Spatial acceleration of a frame (after forwardKinematics with v and a): the time derivative of the frame
/// twist expressed in `rf` (for Local: the body acceleration; for World: the spatial acceleration).
inline Motion frameAcceleration(const Model& m, Data& d, Index frame, ReferenceFrame rf = ReferenceFrame::Local) {
  DMC_CHECK_ARGUMENT_INDEX(frame, m.frames.size(), "frameAcceleration: frame");
  const Frame& f = m.frames[frame];
  const Motion local = f.placement.actInv(d.a[f.body]);
  return detail::expressMotion(updateFramePlacement(m, d, frame), local, rf);
}

/// Classical acceleration of a frame: [p-ddot of its origin; w-dot], in F's axes (Local) or world axes
/// (WorldAligned, World); after forwardKinematics with v and a.
inline Motion frameClassicalAcceleration(const Model& m, Data& d, Index frame,
                                         ReferenceFrame rf = ReferenceFrame::Local) {
  DMC_CHECK_ARGUMENT_INDEX(frame, m.frames.size(), "frameClassicalAcceleration: frame");
  const Frame& f = m.frames[frame];
  const Motion vl = f.placement.actInv(d.v[f.body]);
  Motion al = f.placement.actInv(d.a[f.body]);
  al.lin += vl.ang.cross(vl.lin);
  const SE3& oMf = updateFramePlacement(m, d, frame);
  if (rf == ReferenceFrame::Local) return al;
  return {oMf.R * al.lin, oMf.R * al.ang};
}

}  // namespace dmc
