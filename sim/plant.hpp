// The Simbody plant of the co-simulation: the robot (from the same URDF and side file as the header
// library), a ground half-space and a table, compliant contact (Hertz + Hunt-Crossley dissipation,
// Stribeck friction) between the side file's contact spheres and the environment, and joint torques
// applied as mobility forces held over each fixed mechanical step.
//
// Frames: world z up, ground at z = scene.groundHeight. All wrenches are forces applied BY the environment
// ON the robot, in world axes.
#pragma once

#include "state_map.hpp"
#include "urdf_simbody.hpp"

#include <dmc/model.hpp>

#include <memory>
#include <string>
#include <vector>

namespace dmc::sim {

/// One surface's contact material (Simbody combines the two surfaces of a contact).
struct ContactMaterialParams {
  double stiffness = 5e7;        ///< Pa (Hertz)
  double dissipation = 1.0;      ///< s/m (Hunt-Crossley)
  double staticFriction = 0.8;
  double dynamicFriction = 0.6;
  double viscousFriction = 0.0;  ///< s/m
};

struct TableParams {
  bool enabled = true;
  Vec3 topCenter = Vec3(0.0, 0.0, 0.6);  ///< world position of the centre of the table top
  Vec3 size = Vec3(0.8, 1.2, 0.1);       ///< x, y extent and thickness, m
  /// Edge length of the brick mesh's faces, m. Sphere-mesh contact is an elastic foundation with one spring
  /// per face, so faces must be much smaller than the contact spheres.
  double meshEdgeLength = 0.01;
  double layerThickness = 0.02;          ///< m: sphere-mesh contact is an elastic foundation of this depth
};

struct SceneParams {
  bool ground = true;
  double groundHeight = 0.0;
  TableParams table;
  ContactMaterialParams robotMaterial, environmentMaterial;
  double transitionVelocity = 0.01;  ///< m/s, Stribeck stiction-to-sliding transition
};

/// The true wrench of one group of contact spheres (a named contact, or spheres with no named contact).
struct ContactTruth {
  Vec3 force = Vec3::Zero();   ///< world axes
  Vec3 moment = Vec3::Zero();  ///< about the contact frame origin (world origin for unnamed), world axes
  int activePoints = 0;        ///< sphere contacts touching now
};

class Plant {
 public:
  /// `urdfPath` must be the URDF `model` was loaded from (dmc::urdf::resolveUrdfPath of its side file).
  /// With `reflectedRotorInertia`, each joint with motor data gets gear_ratio^2 * rotor_inertia as armature
  /// (see buildSimbodyTree for how, and what it approximates).
  Plant(const Model& model, const std::string& urdfPath, const SceneParams& scene, double mechanicalStep,
        bool reflectedRotorInertia = true);

  /// Set the whole state (dmc conventions); restarts the integrator at time t.
  void setState(const VecX& q, const VecX& v, double t = 0.0);
  void getState(VecX& q, VecX& v) const;
  double time() const;
  double step() const { return h_; }

  /// Joint torques (size model.numActuated(), actuated-joint order), held until changed.
  void setJointTorques(const VecX& tau);

  /// Lock every actuated joint at its current angle (tests: a rigid posture on a free-floating root).
  void lockJoints(bool locked);

  /// Advance one mechanical step.
  void advance();

  /// Contact truth: one entry per model.contacts (named contacts), then one for every other sphere.
  const std::vector<ContactTruth>& contacts();
  /// Sum of all contact forces on the robot (world).
  Vec3 totalContactForce();
  /// Mechanical energy of the system: kinetic + gravitational + elastic contact energy.
  double energy() const;

  const Model& model() const { return model_; }
  const SimbodyTree& tree() const { return *tree_; }
  const SimTK::State& state() const;

 private:
  void attachContactGeometry(const SceneParams& scene);
  void updateContacts();

  const Model& model_;
  std::unique_ptr<SimbodyTree> tree_;
  std::unique_ptr<SimTK::ContactTrackerSubsystem> tracker_;
  std::unique_ptr<SimTK::CompliantContactSubsystem> contact_;
  std::unique_ptr<SimTK::Force::DiscreteForces> torques_;
  std::unique_ptr<StateMap> map_;
  std::unique_ptr<SimTK::Integrator> integ_;
  double h_;
  std::vector<int> sphereGroup_;                    ///< per robot contact sphere: contact group
  std::vector<int> surfaceMobod_, surfaceOrdinal_;  ///< where each sphere was attached
  std::vector<SimTK::ContactSurfaceIndex> surfaceIndex_;
  std::vector<ContactTruth> truth_;
  double truthTime_ = -1.0;
  SimTK::Vector mobilityForces_;
};

}  // namespace dmc::sim
