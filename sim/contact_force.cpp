#include "contact_force.hpp"

#include "state_map.hpp"

#include <dmc/errors.hpp>

#include <algorithm>
#include <cmath>
#include <utility>

namespace dmc::sim {
namespace {

/// Slip speeds below this carry no friction (Simbody's SignificantReal, about 2e-14).
constexpr double kNoSlip = 1.9e-14;

}  // namespace

AnalyticContact::AnalyticContact(const SimTK::SimbodyMatterSubsystem& matter, std::vector<ContactSite> sites,
                                 const ContactEnvironment& env)
    : matter_(matter), sites_(std::move(sites)), env_(env) {
  for (const ContactSite& s : sites_)
    if (!(s.radius > 0.0) || !s.station.allFinite()) throw ConfigError("contact: a sphere needs a finite centre and radius > 0");
  if (env_.table && !(env_.tableHalf.minCoeff() > 0.0 && env_.layerThickness > 0.0))
    throw ConfigError("contact: the table needs a positive size and layer thickness");
  // Every pair a sphere can be in, once: no allocation in the step.
  scratch_.reserve(3 * sites_.size() + sites_.size() * sites_.size() / 2 + 4);
  kin_.resize(sites_.size());
  for (const ContactSite& site : sites_) {
    const auto it = std::find(bodies_.begin(), bodies_.end(), site.body);
    siteBody_.push_back(static_cast<int>(it - bodies_.begin()));
    if (it == bodies_.end()) bodies_.push_back(site.body);
  }
  for (std::size_t i = 0; i < sites_.size(); ++i)
    if (sites_[i].kind == ContactSite::Free) freeSites_.push_back(static_cast<int>(i));
  motion_.resize(bodies_.size());
}

void AnalyticContact::kinematics(const SimTK::State& s) const {
  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    const SimTK::MobilizedBody& mb = matter_.getMobilizedBody(bodies_[b]);
    const SimTK::Transform& X = mb.getBodyTransform(s);
    const SimTK::SpatialVec& V = mb.getBodyVelocity(s);
    motion_[b] = {fromSim(X.R()), fromSim(X.p()), fromSim(V[1]), fromSim(V[0])};
  }
  for (std::size_t i = 0; i < sites_.size(); ++i) {
    const BodyMotion& m = motion_[static_cast<std::size_t>(siteBody_[i])];
    Kinematics& k = kin_[i];
    k.centre = m.origin + m.R * sites_[i].station;
    k.omega = m.omega;
    k.velocity = m.velocity + m.omega.cross(k.centre - m.origin);
  }
}

Vec3 AnalyticContact::withFriction(const contact::PairLaw& l, double fn, double fnRate, const Vec3& n, const Vec3& slip,
                                   Mat3& damping) const {
  const Vec3 vt = slip - slip.dot(n) * n;
  const double speed = vt.norm();
  Vec3 f = fn * n;
  damping = fnRate * n * n.transpose();
  if (fn > 0.0 && speed > kNoSlip) {
    const double mu = contact::stribeck(l, speed, env_.transitionVelocity);
    f -= mu * fn / speed * vt;
    // Along the slip: the slope of mu (its rise; the fall to mu_d feeds energy and is left out). Across
    // it: mu fn / |vt|, the rate at which a sideways velocity turns the friction force.
    const Vec3 t = vt / speed;
    const Mat3 across = Mat3::Identity() - n * n.transpose() - t * t.transpose();
    const double along = std::max(0.0, contact::stribeckSlope(l, speed, env_.transitionVelocity));
    damping += fn * (along * t * t.transpose() + mu / speed * across);
  }
  return f;
}

/// The ground is surface 1 (Simbody's half-space/sphere order): it takes share1 of the penetration.
bool AnalyticContact::ground(const ContactSite& a, const Kinematics& k, SiteContact& c, double* energy) const {
  const double d = a.radius - (k.centre.z() - env_.groundHeight);
  if (!(d > 0.0)) return false;
  const contact::PairLaw l = contact::hertzPair(env_.material, a.material);
  const Vec3 n = Vec3::UnitZ();
  c.point = Vec3(k.centre.x(), k.centre.y(), env_.groundHeight - l.share1 * d);
  const Vec3 slip = k.velocity + k.omega.cross(c.point - k.centre);
  const double fn = contact::hertzNormal(l, a.radius, d, -slip.dot(n));
  c.force = withFriction(l, fn, contact::hertzNormalRate(l, a.radius, d, -slip.dot(n)), n, slip, c.damping);
  if (energy) *energy += contact::hertzEnergy(l, a.radius, d);
  return fn > 0.0;
}

/// The sphere is surface 1 and the table surface 2 (Simbody's sphere/mesh order).
bool AnalyticContact::table(const ContactSite& a, const Kinematics& k, SiteContact& c, double* energy) const {
  const Vec3 local = k.centre - env_.tableCenter;
  const Vec3 nearest = local.cwiseMax(-env_.tableHalf).cwiseMin(env_.tableHalf);
  Vec3 n;
  double e;  // the centre's distance from the plane it presses on
  if (nearest != local) {
    const Vec3 away = local - nearest;
    e = away.norm();
    if (!(e < a.radius)) return false;
    n = away / e;
  } else {  // centre inside the box: out through the nearest face
    const Vec3 gap = env_.tableHalf - local.cwiseAbs();
    int i = 0;
    gap.minCoeff(&i);
    n = Vec3::Zero();
    n[i] = local[i] >= 0.0 ? 1.0 : -1.0;
    e = -gap[i];
  }
  const double d = a.radius - e;
  const contact::PairLaw l = contact::foundationPair(a.material, env_.material, env_.layerThickness);
  c.point = k.centre - (e + (1.0 - l.share1) * d) * n;
  const Vec3 slip = k.velocity + k.omega.cross(c.point - k.centre);
  const double fn = contact::foundationNormal(l, a.radius, d, -k.velocity.dot(n));
  c.force = withFriction(l, fn, contact::foundationNormalRate(l, a.radius, d, -k.velocity.dot(n)), n, slip, c.damping);
  if (energy) *energy += contact::foundationEnergy(l, a.radius, d);
  return fn > 0.0;
}

/// Sphere a is surface 1; the force is computed on b and reported on a.
bool AnalyticContact::sphere(const ContactSite& a, const Kinematics& ka, const ContactSite& b, const Kinematics& kb,
                             SiteContact& c, double* energy) const {
  const Vec3 p12 = kb.centre - ka.centre;
  const double dist = p12.norm();
  const double d = a.radius + b.radius - dist;
  if (!(d > 0.0) || !(dist > 0.0)) return false;
  const Vec3 n = p12 / dist;
  const contact::PairLaw l = contact::hertzPair(a.material, b.material);
  const double R = a.radius * b.radius / (a.radius + b.radius);
  c.point = ka.centre + (a.radius - l.share1 * d) * n;
  const Vec3 slip = (kb.velocity + kb.omega.cross(c.point - kb.centre)) - (ka.velocity + ka.omega.cross(c.point - ka.centre));
  const double fn = contact::hertzNormal(l, R, d, -slip.dot(n));
  // The force on a is minus that of the slip of b against a: its damping in a's velocity is the same.
  c.force = -withFriction(l, fn, contact::hertzNormalRate(l, R, d, -slip.dot(n)), n, slip, c.damping);
  if (energy) *energy += contact::hertzEnergy(l, R, d);
  return fn > 0.0;
}

void AnalyticContact::pairs(const SimTK::State& s, std::vector<SiteContact>& out, double* energy) const {
  out.clear();
  if (&out == &scratch_) {  // the stamp pairsAt checks: scratch_ now holds s's pairs
    scratchState_ = &s;
    scratchQ_ = s.getQValueVersion();
    scratchU_ = s.getUValueVersion();
  }
  const int n = static_cast<int>(sites_.size());
  kinematics(s);
  for (int i = 0; i < n; ++i) {
    const ContactSite& a = sites_[static_cast<std::size_t>(i)];
    const Kinematics& ka = kin_[static_cast<std::size_t>(i)];
    SiteContact c;
    c.site = i;
    if (a.kind != ContactSite::SensorPlane) {
      c.other = -1;
      if (env_.ground && ground(a, ka, c, energy)) out.push_back(c);
      c.other = -2;
      if (env_.table && table(a, ka, c, energy)) out.push_back(c);
    }
    // Free bodies touch every sphere; the robot's and the planes' touch only free bodies (a pair of free
    // sites once, from its lower index; a site that is not free is never in the list). The list of free
    // sites keeps the robot's many spheres from walking all the others at every evaluation.
    for (const int j : freeSites_) {
      if (a.kind == ContactSite::Free && j <= i) continue;
      c.other = j;
      if (sphere(a, ka, sites_[static_cast<std::size_t>(j)], kin_[static_cast<std::size_t>(j)], c, energy)) out.push_back(c);
    }
  }
}

void AnalyticContact::evaluate(const SimTK::State& s, std::vector<SiteContact>& out) const { pairs(s, out, nullptr); }

const std::vector<SiteContact>& AnalyticContact::pairsAt(const SimTK::State& s, std::vector<SiteContact>& out) const {
  if (scratchState_ == &s && scratchQ_ == s.getQValueVersion() && scratchU_ == s.getUValueVersion()) return scratch_;
  pairs(s, out, nullptr);
  return out;
}

void AnalyticContact::calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                                SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector&) const {
  StageScope scope(profile_, StepProfile::Contact);
  pairs(s, scratch_, nullptr);
  auto apply = [&](int site, const Vec3& point, const Vec3& f) {
    const int b = siteBody_[static_cast<std::size_t>(site)];
    const Vec3& origin = motion_[static_cast<std::size_t>(b)].origin;
    bodyForces[bodies_[static_cast<std::size_t>(b)]] += SimTK::SpatialVec(toSim(Vec3((point - origin).cross(f))), toSim(f));
  };
  for (const SiteContact& c : scratch_) {
    apply(c.site, c.point, c.force);
    if (c.other >= 0) apply(c.other, c.point, Vec3(-c.force));
  }
}

SimTK::Real AnalyticContact::calcPotentialEnergy(const SimTK::State& s) const {
  double energy = 0.0;
  pairs(s, scratch_, &energy);
  return energy;
}

}  // namespace dmc::sim
