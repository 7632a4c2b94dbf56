// Configuration-space operations: neutral, integrate, difference, normalize, random configurations.
#pragma once

#include <dmc/argument_checks.hpp>
#include <dmc/model.hpp>

#include <random>

namespace dmc {

using ConstVecRefQ = const Eigen::Ref<const VecX>&;

namespace detail {
inline SE3 freeFlyerPlacement(const Eigen::Ref<const VecX>& q, int i) {
  const Quat Q(q[i + 6], q[i + 3], q[i + 4], q[i + 5]);
  return {Q.normalized().toRotationMatrix(), q.segment<3>(i)};
}

/// An output argument (Eigen's const-reference idiom, so that blocks bind), its size checked.
template <class Out>
inline Eigen::MatrixBase<Out>& output(const Eigen::MatrixBase<Out>& out, int size, const char* what) {
  DMC_CHECK_ARGUMENT_SIZE(out.size(), size, what);
  return const_cast<Eigen::MatrixBase<Out>&>(out);
}

/// The configuration walk every operation below shares: for each body in order, freeFlyer(iq, iv) for the
/// free-flyer root and oneDof(iq, iv) for an actuated joint (a fixed root has no coordinates).
template <class FreeFlyer, class OneDof>
inline void forEachJoint(const Model& m, FreeFlyer&& freeFlyer, OneDof&& oneDof) {
  for (Index b = 0; b < m.nbodies; ++b) {
    if (m.jointType[b] == JointType::FreeFlyer) freeFlyer(m.idxQ[b], m.idxV[b]);
    else if (m.isActuated(b)) oneDof(m.idxQ[b], m.idxV[b]);
  }
}
}  // namespace detail

/// Root at the origin with identity orientation; joints at 0 clamped into their limits.
inline VecX neutral(const Model& m) {
  VecX q = VecX::Zero(m.nq);
  if (m.hasFreeFlyer()) q[6] = 1.0;
  for (Index b = 1; b < m.nbodies; ++b) {
    const int i = m.idxQ[b];
    q[i] = std::min(std::max(0.0, m.lowerPositionLimit[i]), m.upperPositionLimit[i]);
  }
  return q;
}

/// qout = q (+) v: the configuration reached from q moving with constant velocity v for unit time
/// (free flyer: the root twist v is in the root frame, qout = q * exp(v)). qout may alias q.
template <class Out>
inline void integrate(const Model& m, ConstVecRefQ q, ConstVecRefQ v, Eigen::MatrixBase<Out> const& qout_) {
  DMC_CHECK_ARGUMENT_SIZE(q.size(), m.nq, "integrate: q");
  DMC_CHECK_ARGUMENT_SIZE(v.size(), m.nv, "integrate: v");
  auto& qout = detail::output(qout_, m.nq, "integrate: qout");
  detail::forEachJoint(
      m,
      [&](int iq, int iv) {
        const Quat Q0(q[iq + 6], q[iq + 3], q[iq + 4], q[iq + 5]);
        const SE3 M = detail::freeFlyerPlacement(q, iq) * exp6(Motion(v.segment<3>(iv), v.segment<3>(iv + 3)));
        Quat Q(M.R);
        if (Q.dot(Q0) < 0.0) Q.coeffs() = -Q.coeffs();  // stay on the same hemisphere as q
        qout.template segment<3>(iq) = M.p;
        qout.template segment<4>(iq + 3) = Q.coeffs();  // (x, y, z, w)
      },
      [&](int iq, int iv) { qout[iq] = q[iq] + v[iv]; });
}

inline VecX integrate(const Model& m, ConstVecRefQ q, ConstVecRefQ v) {
  VecX out(m.nq);
  integrate(m, q, v, out);
  return out;
}

/// vout = q1 (-) q0: the constant velocity that takes q0 to q1 in unit time (inverse of integrate).
template <class Out>
inline void difference(const Model& m, ConstVecRefQ q0, ConstVecRefQ q1, Eigen::MatrixBase<Out> const& vout_) {
  auto& vout = detail::output(vout_, m.nv, "difference: vout");
  DMC_CHECK_ARGUMENT_SIZE(q0.size(), m.nq, "difference: q0");
  DMC_CHECK_ARGUMENT_SIZE(q1.size(), m.nq, "difference: q1");
  auto rootTwist = [&](int iq, int iv) {
    const Motion nu = log6(detail::freeFlyerPlacement(q0, iq).inverse() * detail::freeFlyerPlacement(q1, iq));
    vout.template segment<3>(iv) = nu.lin;
    vout.template segment<3>(iv + 3) = nu.ang;
  };
  detail::forEachJoint(m, rootTwist, [&](int iq, int iv) { vout[iv] = q1[iq] - q0[iq]; });
}

inline VecX difference(const Model& m, ConstVecRefQ q0, ConstVecRefQ q1) {
  VecX out(m.nv);
  difference(m, q0, q1, out);
  return out;
}

/// Normalize the root quaternion in place.
inline void normalize(const Model& m, Eigen::Ref<VecX> q) {
  DMC_CHECK_ARGUMENT_SIZE(q.size(), m.nq, "normalize: q");
  if (m.hasFreeFlyer()) q.segment<4>(3).normalize();
}

/// A random configuration: joints uniform within limits (unbounded ones within [-pi, pi]), root position
/// uniform in [-1, 1]^3 m, root orientation uniform on SO(3).
template <class Rng>
inline VecX randomConfiguration(const Model& m, Rng& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> n(0.0, 1.0);
  VecX q = neutral(m);
  detail::forEachJoint(
      m,
      [&](int iq, int) {
        for (int k = 0; k < 3; ++k) q[iq + k] = u(rng);
        Eigen::Vector4d c(n(rng), n(rng), n(rng), n(rng));
        q.segment<4>(iq + 3) = c.normalized();
      },
      [&](int iq, int) {
        double lo = m.lowerPositionLimit[iq], hi = m.upperPositionLimit[iq];
        if (!std::isfinite(lo) || !std::isfinite(hi)) { lo = -M_PI; hi = M_PI; }
        q[iq] = lo + 0.5 * (u(rng) + 1.0) * (hi - lo);
      });
  return q;
}

}  // namespace dmc
