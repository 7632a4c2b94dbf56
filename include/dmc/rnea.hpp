// Recursive Newton-Euler inverse dynamics: tau = M(q) a + C(q, v) v + g(q) - sum_k J_k^T w_k.
#pragma once

#include <dmc/forward_kinematics.hpp>

#include <vector>

namespace dmc {

/// An external wrench applied BY the environment ON the robot at a frame.
struct FrameWrench {
  Index frame = kInvalidIndex;
  Force wrench;  ///< [f; n], n about the frame origin (World: about the world origin)
  ReferenceFrame reference = ReferenceFrame::Local;
};

namespace detail {
inline void rneaForward(const Model& m, Data& d, ConstVecRef q, ConstVecRef v, ConstVecRef a) {
  DMC_CHECK_ARGUMENT_SIZE(q.size(), m.nq, "rnea: q");
  DMC_CHECK_ARGUMENT_SIZE(v.size(), m.nv, "rnea: v");
  DMC_CHECK_ARGUMENT_SIZE(a.size(), m.nv, "rnea: a");
  for (Index b = 0; b < m.nbodies; ++b) {
    updateBodyPlacement(m, d.liMi, d.oMi, b, q);
    const Index p = m.parent[b];
    const Motion vj = jointMotion(m, b, v);
    const Motion aj = jointMotion(m, b, a);
    if (p >= 0) {
      d.v[b] = d.liMi[b].actInv(d.v[p]) + vj;
      d.a[b] = d.liMi[b].actInv(d.a[p]) + aj + d.v[b].cross(vj);
    } else {
      d.v[b] = vj;
      // Gravity as a fictitious upward acceleration of the world, seen in the root frame.
      d.a[b] = aj + Motion(-(d.oMi[b].R.transpose() * m.gravity), Vec3::Zero());
    }
    const Inertia& I = m.inertia[b];
    d.f[b] = I * d.a[b] + crossForce(d.v[b], I * d.v[b]);
  }
}
inline void rneaBackward(const Model& m, Data& d) {
  for (Index b = m.nbodies - 1; b >= 0; --b) {
    jointProjectForce(m, b, d.f[b], d.tau);
    const Index p = m.parent[b];
    if (p >= 0) d.f[p] += d.liMi[b].act(d.f[b]);
  }
}
}  // namespace detail

/// data.tau = ID(q, v, a); also placements, twists, accelerations (with -gravity) and joint wrenches.
inline const VecX& rnea(const Model& m, Data& d, ConstVecRef q, ConstVecRef v, ConstVecRef a) {
  detail::rneaForward(m, d, q, v, a);
  detail::rneaBackward(m, d);
  return d.tau;
}

/// As above with external wrenches on frames (pointer + count, so callers keep their own storage).
inline const VecX& rnea(const Model& m, Data& d, ConstVecRef q, ConstVecRef v, ConstVecRef a,
                        const FrameWrench* fext, std::size_t count) {
  for (std::size_t k = 0; k < count; ++k) DMC_CHECK_ARGUMENT_INDEX(fext[k].frame, m.frames.size(), "rnea: fext[k].frame");
  detail::rneaForward(m, d, q, v, a);
  for (std::size_t k = 0; k < count; ++k) {
    const FrameWrench& w = fext[k];
    const Frame& fr = m.frames[w.frame];
    Force inBody;
    switch (w.reference) {
      case ReferenceFrame::Local: inBody = fr.placement.act(w.wrench); break;
      case ReferenceFrame::WorldAligned: {
        const Mat3 R = d.oMi[fr.body].R * fr.placement.R;  // frame axes in world
        inBody = fr.placement.act(Force(R.transpose() * w.wrench.lin, R.transpose() * w.wrench.ang));
        break;
      }
      case ReferenceFrame::World: inBody = d.oMi[fr.body].actInv(w.wrench); break;
    }
    d.f[fr.body] -= inBody;
  }
  detail::rneaBackward(m, d);
  return d.tau;
}

/// As above with one external wrench per body (an array of m.nbodies): w[b] acts on body b, expressed as
/// `rf` says of the body's frame (Local: body axes, about its origin; WorldAligned: world axes, about its
/// origin, as a simulator's per-body force sums come; World: world axes, about the world origin).
inline const VecX& rneaBodyWrenches(const Model& m, Data& d, ConstVecRef q, ConstVecRef v, ConstVecRef a,
                                    const Force* w, ReferenceFrame rf) {
  detail::rneaForward(m, d, q, v, a);
  for (Index b = 0; b < m.nbodies; ++b) {
    const Mat3& R = d.oMi[b].R;
    switch (rf) {
      case ReferenceFrame::Local: d.f[b] -= w[b]; break;
      case ReferenceFrame::WorldAligned: d.f[b] -= Force(R.transpose() * w[b].lin, R.transpose() * w[b].ang); break;
      case ReferenceFrame::World: d.f[b] -= d.oMi[b].actInv(w[b]); break;
    }
  }
  detail::rneaBackward(m, d);
  return d.tau;
}

inline const VecX& rnea(const Model& m, Data& d, ConstVecRef q, ConstVecRef v, ConstVecRef a,
                        const std::vector<FrameWrench>& fext) {
  return rnea(m, d, q, v, a, fext.data(), fext.size());
}

}  // namespace dmc
