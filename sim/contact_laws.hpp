// The compliant contact laws of the plant, in closed form, as Simbody 3.7's CompliantContactSubsystem
// states them (its HertzCircular and ElasticFoundation generators; CompliantContactSubsystem.cpp), so that
// the analytic contact (contact_force.hpp) and Simbody's tracker path compute the same physics:
//
//  * Hertz with Hunt-Crossley dissipation (sphere against half-space or sphere):
//      f = 4/3 E* sqrt(R) d^1.5 (1 + 1.5 c ddot),  1/E*^(2/3) = 1/k1^(2/3) + 1/k2^(2/3),
//    each surface deforming by its share s_i of d (s1 = k2^(2/3) / (k1^(2/3) + k2^(2/3)));
//  * elastic foundation (a sphere on a face of the table): a bed of springs of depth h, pressure
//    kh * delta with kh = (k1/h)(k2/h)/(k1/h + k2/h), each spring's deflection delta measured radially to
//    the sphere's surface and pushing along the radius (Simbody's per-face rule). Integrated over a flat
//    face in the continuum limit of the mesh (faces much smaller than the contact patch):
//      f = pi kh e d^2 (spring) + 2 pi kh c v e^2 (r ln(r/e) - d) (dissipation, approach speed v),
//    with e = r - d the centre's height above the face;
//  * Stribeck friction (both): mu(|v_t|) rises smoothly (a quintic step) from 0 to mu_s at the transition
//    velocity, falls to mu_d by three times it, plus mu_v |v_t|; F_t = -mu f_n v_t / |v_t|. Coefficients
//    combine as 2 a b / (a + b); dissipations as c = s1 c1 + s2 c2.
// Units: Pa (Hertz) or Pa per m of thickness (foundation), s/m, m, m/s, N.
#pragma once

#include <algorithm>
#include <cmath>

namespace dmc::sim::contact {

/// One surface's material (what ContactMaterialParams holds).
struct Material {
  double stiffness = 0.0;    ///< Pa
  double dissipation = 0.0;  ///< s/m
  double staticFriction = 0.0, dynamicFriction = 0.0, viscousFriction = 0.0;
};

/// A pair's combined coefficients.
struct PairLaw {
  double stiffness = 0.0;  ///< Hertz: E* (Pa); foundation: kh (Pa/m)
  double dissipation = 0.0;
  double share1 = 0.5;     ///< the fraction of the penetration taken by surface 1
  double mus = 0.0, mud = 0.0, muv = 0.0;
};

inline double harmonicFriction(double a, double b) { return a + b > 0.0 ? 2.0 * a * b / (a + b) : 0.0; }

inline void combineFriction(const Material& a, const Material& b, PairLaw& l) {
  l.mus = harmonicFriction(a.staticFriction, b.staticFriction);
  l.mud = harmonicFriction(a.dynamicFriction, b.dynamicFriction);
  l.muv = harmonicFriction(a.viscousFriction, b.viscousFriction);
}

/// Hertz pair (surface 1, surface 2).
inline PairLaw hertzPair(const Material& m1, const Material& m2) {
  const double k1 = std::cbrt(m1.stiffness * m1.stiffness), k2 = std::cbrt(m2.stiffness * m2.stiffness);
  PairLaw l;
  l.share1 = k2 / (k1 + k2);
  const double k = k1 * l.share1;  // (k1 k2 / (k1 + k2)) = E*^(2/3)
  l.stiffness = k * std::sqrt(k);
  l.dissipation = m1.dissipation * l.share1 + m2.dissipation * (1.0 - l.share1);
  combineFriction(m1, m2, l);
  return l;
}

/// Foundation pair: two layers of the same thickness h in series (Simbody gives a sphere without a
/// thickness of its own the mesh's).
inline PairLaw foundationPair(const Material& m1, const Material& m2, double h) {
  const double k1 = m1.stiffness / h, k2 = m2.stiffness / h;
  PairLaw l;
  l.share1 = k2 / (k1 + k2);
  l.stiffness = k1 * l.share1;
  l.dissipation = m1.dissipation * l.share1 + m2.dissipation * (1.0 - l.share1);
  combineFriction(m1, m2, l);
  return l;
}

/// Normal force of a Hertz contact at penetration d > 0, effective radius R, penetration rate ddot (> 0
/// compressing); zero when the dissipation would make it pull.
inline double hertzNormal(const PairLaw& l, double R, double d, double ddot) {
  if (!(d > 0.0)) return 0.0;
  const double f = 4.0 / 3.0 * l.stiffness * std::sqrt(R) * d * std::sqrt(d);
  return std::max(0.0, f * (1.0 + 1.5 * l.dissipation * ddot));
}
inline double hertzEnergy(const PairLaw& l, double R, double d) {
  return d > 0.0 ? 0.4 * (4.0 / 3.0 * l.stiffness * std::sqrt(R) * d * std::sqrt(d)) * d : 0.0;
}

/// Normal force of a sphere of radius r at depth d (0 < d < r) into a flat foundation, approaching at v.
inline double foundationNormal(const PairLaw& l, double r, double d, double v) {
  if (!(d > 0.0)) return 0.0;
  const double e = std::max(r - d, 1e-9 * r);
  const double spring = M_PI * l.stiffness * e * d * d;
  // r ln(r/e) - d, written through log1p for small d/r (it is d^2/(2r) to first order).
  const double g = -r * std::log1p(-std::min(d, r * (1.0 - 1e-9)) / r) - d;
  const double damping = 2.0 * M_PI * l.stiffness * l.dissipation * v * e * e * g;
  return std::max(0.0, spring + damping);
}
/// Its elastic energy (d/dd of it is the spring force).
inline double foundationEnergy(const PairLaw& l, double r, double d) {
  return d > 0.0 ? M_PI * l.stiffness * (r * d * d * d / 3.0 - d * d * d * d / 4.0) : 0.0;
}

/// d f / d ddot of hertzNormal (N s/m): the Hunt-Crossley damping's rate, zero where the force is zero.
inline double hertzNormalRate(const PairLaw& l, double R, double d, double ddot) {
  if (!(hertzNormal(l, R, d, ddot) > 0.0)) return 0.0;
  return 4.0 / 3.0 * l.stiffness * std::sqrt(R) * d * std::sqrt(d) * 1.5 * l.dissipation;
}

/// d f / d v of foundationNormal (N s/m), zero where the force is zero.
inline double foundationNormalRate(const PairLaw& l, double r, double d, double v) {
  if (!(foundationNormal(l, r, d, v) > 0.0)) return 0.0;
  const double e = std::max(r - d, 1e-9 * r);
  const double g = -r * std::log1p(-std::min(d, r * (1.0 - 1e-9)) / r) - d;
  return 2.0 * M_PI * l.stiffness * l.dissipation * e * e * g;
}

/// Stribeck friction coefficient at slip speed vt (m/s), transition velocity vtr.
inline double stribeck(const PairLaw& l, double vt, double vtr) {
  const auto step5 = [](double x) { return x * x * x * (10.0 + x * (-15.0 + 6.0 * x)); };
  const double v = vt / vtr;
  double mu = l.mud;
  if (v < 1.0) mu = l.mus * step5(v);
  else if (v < 3.0) mu = l.mus - (l.mus - l.mud) * step5(0.5 * (v - 1.0));
  return mu + l.muv * vt;
}

/// d mu / d vt of stribeck (s/m): positive while it rises to mu_s, negative on the fall to mu_d.
inline double stribeckSlope(const PairLaw& l, double vt, double vtr) {
  const auto dstep5 = [](double x) { return 30.0 * x * x * (1.0 - x) * (1.0 - x); };
  const double v = vt / vtr;
  double slope = 0.0;
  if (v < 1.0) slope = l.mus * dstep5(v) / vtr;
  else if (v < 3.0) slope = -(l.mus - l.mud) * dstep5(0.5 * (v - 1.0)) * 0.5 / vtr;
  return slope + l.muv;
}

}  // namespace dmc::sim::contact
