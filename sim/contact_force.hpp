// The plant's analytic contact: one Simbody force element that computes every sphere's contact in closed
// form (contact_laws.hpp) against the ground (a half-space: Hertz), the table (a box: elastic foundation on
// the face the sphere presses into) and other spheres (Hertz), with Stribeck friction -- the laws Simbody's
// compliant contact applies on the same pairs, without its contact tracker, triangle mesh and caches.
//
// The table is a box whose edges act rounded: a sphere whose centre is above a face presses on that face's
// plane; beyond an edge or a corner, on the plane through the nearest point of the box, normal to the line
// from it to the centre. (The mesh treats an edge as its faces; the two differ only within one contact
// radius, a few millimetres, of an edge.)
//
// Which pairs touch follows the plant's cliques: robot spheres touch the environment and free bodies
// (pendulums), never each other; sensor-plane spheres touch free bodies only; free bodies touch everything.
// Frames: world z up; forces are those applied to the sphere of `site`, world axes.
#pragma once

#include "contact_laws.hpp"
#include "step_profile.hpp"

#include <dmc/spatial.hpp>

#include <Simbody.h>

#include <vector>

namespace dmc::sim {

/// A contact sphere on a Simbody body.
struct ContactSite {
  enum Kind { Robot, SensorPlane, Free };
  Kind kind = Robot;
  SimTK::MobilizedBodyIndex body;
  Vec3 station = Vec3::Zero();  ///< sphere centre in the body frame, m
  double radius = 0.0;
  contact::Material material;
};

struct ContactEnvironment {
  bool ground = false;
  double groundHeight = 0.0;
  bool table = false;
  Vec3 tableCenter = Vec3::Zero();  ///< box centre, world
  Vec3 tableHalf = Vec3::Zero();    ///< half extents, m (axis-aligned)
  double layerThickness = 0.02;     ///< the table's elastic foundation depth, m
  contact::Material material;       ///< ground and table
  double transitionVelocity = 0.01;  ///< m/s
};

/// One touching pair's result.
struct SiteContact {
  int site = -1;   ///< the sphere the force acts on
  int other = -1;  ///< the other sphere, or -1 (ground), -2 (table)
  Vec3 point = Vec3::Zero();  ///< where it acts, world
  Vec3 force = Vec3::Zero();  ///< on `site` (the opposite on `other`), world
  /// The force's damping: -d force / d (the site's point velocity relative to the other), world axes, its
  /// dissipative part only -- the normal damping's rate along n, friction's rise and its turning across the
  /// slip, not the Stribeck fall nor the friction's change with the normal force. Symmetric, positive
  /// semidefinite: what an integrator implicit in the contact velocities needs (Plant).
  Mat3 damping = Mat3::Zero();
};

class AnalyticContact : public SimTK::Force::Custom::Implementation {
 public:
  AnalyticContact(const SimTK::SimbodyMatterSubsystem& matter, std::vector<ContactSite> sites,
                  const ContactEnvironment& env);

  /// Every touching pair at the state (realized to Velocity), appended to `out` after clearing it.
  void evaluate(const SimTK::State& s, std::vector<SiteContact>& out) const;
  /// The touching pairs at s: those of the force evaluation of s's Dynamics stage when that ran at s's very
  /// q and u (the same State object, the same q and u value versions: the pairs depend on nothing else),
  /// else evaluated now into `out`. The plant's damping and truth read the step's pairs this way.
  const std::vector<SiteContact>& pairsAt(const SimTK::State& s, std::vector<SiteContact>& out) const;
  const std::vector<ContactSite>& sites() const { return sites_; }
  void setProfile(StepProfile* p) { profile_ = p; }

  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                 SimTK::Vector_<SimTK::Vec3>& particleForces, SimTK::Vector& mobilityForces) const override;
  SimTK::Real calcPotentialEnergy(const SimTK::State& s) const override;

 private:
  struct Kinematics {
    Vec3 centre, velocity, omega;
  };
  struct BodyMotion {
    Mat3 R;
    Vec3 origin, velocity, omega;  ///< world
  };
  /// Every site's centre and velocity, each body's transform and velocity read once.
  void kinematics(const SimTK::State& s) const;
  /// Sphere a against the ground, the table, sphere b: false when not touching.
  bool ground(const ContactSite& a, const Kinematics& ka, SiteContact& c, double* energy) const;
  bool table(const ContactSite& a, const Kinematics& ka, SiteContact& c, double* energy) const;
  bool sphere(const ContactSite& a, const Kinematics& ka, const ContactSite& b, const Kinematics& kb, SiteContact& c,
              double* energy) const;
  /// The normal force plus friction from the slip velocity of the sphere's point at the contact, and into
  /// c.damping their dissipative velocity derivative (fnRate: d fn / d approach speed).
  Vec3 withFriction(const contact::PairLaw& l, double fn, double fnRate, const Vec3& n, const Vec3& slip,
                    Mat3& damping) const;
  /// Every pair; `energy` (optional) sums the elastic energy.
  void pairs(const SimTK::State& s, std::vector<SiteContact>& out, double* energy) const;

  const SimTK::SimbodyMatterSubsystem& matter_;
  std::vector<ContactSite> sites_;
  ContactEnvironment env_;
  mutable std::vector<SiteContact> scratch_;  ///< calcForce's pairs, of the state stamped here:
  mutable const SimTK::State* scratchState_ = nullptr;
  mutable SimTK::ValueVersion scratchQ_ = -1, scratchU_ = -1;
  std::vector<SimTK::MobilizedBodyIndex> bodies_;  ///< the bodies that carry sites, once each
  std::vector<int> siteBody_;                      ///< per site: its entry in bodies_
  std::vector<int> freeSites_;                     ///< the Free sites, in increasing order
  mutable std::vector<Kinematics> kin_;
  mutable std::vector<BodyMotion> motion_;
  StepProfile* profile_ = nullptr;
};

}  // namespace dmc::sim
