// The Simbody plant of the co-simulation: the robot (from the same URDF and side file as the header
// library), a ground half-space and a table, compliant contact (Hertz + Hunt-Crossley dissipation,
// Stribeck friction) between the side file's contact spheres and the environment, and joint torques
// applied as mobility forces held over each fixed mechanical step.
//
// Reflected rotor inertia (armature): Simbody has no armature element, and a rotor-shaped disk on the
// child body is wrong by several times on the joints it hangs from (it turns with the parent at the link's
// rate, the real rotor at r times the joint's). The plant therefore integrates the equations of motion
// itself (a fixed step on Simbody's state, Integrator below) with the accelerations of
//   (M + D) udot = f,   D = diag(r^2 J_rotor) on the actuated joints,
// obtained from Simbody's own udot_s = M^-1 f as udot = udot_s - (M + D)^-1 D udot_s, or -- the default
// contact-implicit Euler between frames -- by solving (M + D + h K) with the right side f - c, the
// inverse dynamics at zero acceleration: Simbody's applied forces less the plant's own RNEA of its
// inertias (Simbody's inverse dynamics to rounding, without its allocations; plant_implicit.cpp), M the
// plant's own CRBA. Kinematics, contact, forces and udot_s are Simbody's. The neglected rotor terms are
// the gyroscopic and parent-rate ones of order r J_rotor (about 3e-3 kg m^2 here, against links of 0.01
// to 10).
//
// Frames: world z up, ground at z = scene.groundHeight. All wrenches are forces applied BY the environment
// ON the robot, in world axes.
#pragma once

#include "contact_force.hpp"
#include "plant_errors.hpp"
#include "state_map.hpp"
#include "step_profile.hpp"
#include "table_mesh.hpp"
#include "urdf_simbody.hpp"

#include <dmc/data.hpp>
#include <dmc/model.hpp>

#include <Eigen/Cholesky>

#include <memory>
#include <optional>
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
  /// The brick mesh's resolution, m: max(size)/2 over it is the number of extra vertices Simbody's
  /// createBrickMesh puts on the whole longest edge, so the faces come out about twice this (0.01 on the
  /// 1.2 m table: 19.7 mm; table_mesh.cpp). Sphere-mesh contact is an elastic foundation with one spring
  /// per triangle, so faces must be much smaller than the contact patches.
  double meshEdgeLength = 0.01;
  /// The mesh's quads split along one diagonal (Simbody's way, the previous path) or around their centres.
  MeshTriangulation meshTriangulation = MeshTriangulation::Diagonal;
  double layerThickness = 0.02;          ///< m: sphere-mesh contact is an elastic foundation of this depth
};

/// An external push: a constant world-frame force on a point of a link, over [start, start + duration).
/// Applied per mechanical step by the step's midpoint, so start and duration are exact on multiples of the
/// mechanical step (0.5 ms by default).
struct Disturbance {
  std::string link;                 ///< URDF link (a dmc body or a link merged into one)
  Vec3 point = Vec3::Zero();        ///< in the link frame, m
  Vec3 force = Vec3::Zero();        ///< world axes, N
  double start = 0.0, duration = 0.0;
};

/// A point mass on a massless rod from a fixed pivot (a taut string), with a contact sphere: the impact
/// experiment's 15 kg mass. Held at `releaseAngle` about `axis` from hanging straight down until
/// `releaseTime`, then free.
struct PendulumParams {
  std::string name = "pendulum";
  double mass = 15.0;           ///< kg
  double radius = 0.08;         ///< m, contact sphere (and the inertia of a solid sphere)
  Vec3 pivot = Vec3::Zero();    ///< world, m
  double length = 1.0;          ///< pivot to the centre of the mass, m
  Vec3 axis = Vec3::UnitY();    ///< swing axis, world
  double releaseAngle = 0.0;    ///< rad, about `axis` from straight down
  double releaseTime = 0.0;     ///< s
  /// Surface of the mass (a padded weight is much softer than the table); unset: the environment's.
  std::optional<ContactMaterialParams> material;
};

/// A force sensor's bare plane as the contact surface (the impact experiment removes the hand, as in the
/// paper): the contact spheres the sensor measures are dropped and replaced by one sphere of `radius`
/// tangent to the sensor plane at the sensor origin -- flat to 1.25 mm over +-5 cm for the default 1 m.
/// It touches only bodies that are neither the robot nor the ground/table (the pendulums), so an arm
/// swinging past the table cannot catch it.
struct SensorPlane {
  std::string sensor;                      ///< force-sensor name
  double radius = 1.0;                     ///< m
  Vec3 outward = Vec3(0.0, 0.0, -1.0);     ///< plane normal out of the robot, sensor axes
};

/// How the plant computes contact forces. Both use the same laws per pair (see contact_force.hpp).
enum class ContactModel {
  Analytic,     ///< closed-form sphere against half-space, box and sphere, as one Simbody force element
  SimbodyMesh,  ///< Simbody's contact tracker and compliant contact; the table as a triangle mesh (elastic foundation)
};

/// When the plant factors (M + D) for the reflected rotor inertia: once per mechanical step at its start
/// configuration (the mass matrix moves by about h |qdot| |dM/dq| / |M|, 1e-4 or less, within a step), or at
/// every Runge-Kutta stage (the previous path, exact to the integrator's order).
enum class ArmatureSolve { PerStep, PerStage };

/// The plant's fixed-step integrator: Kutta's third-order Runge-Kutta (three evaluations per step),
/// semi-implicit (symplectic) Euler (one: u from the start's accelerations, then q from the new u), or one
/// of two implicit in the contact velocities (sim/plant_implicit.cpp; the analytic contact only): that
/// Euler with the contact damping implicit (one evaluation), and Verwer's second-order Rosenbrock method
/// ROS2 (two).
enum class Integrator { Kutta3, SemiImplicitEuler, LinearlyImplicitEuler, Rosenbrock2 };
/// The integrators implicit in the contact velocities: they need the analytic contact's damping.
inline bool contactImplicit(Integrator i) { return i == Integrator::LinearlyImplicitEuler || i == Integrator::Rosenbrock2; }

struct SceneParams {
  // The plant's numerics (scenario section `plant:`).
  /// The contact-implicit Euler: one evaluation a step, and stable on the stiff friction behind light links
  /// where the explicit methods chatter (test Cosim.KickedElasticArmsDoNotChatterUnderTheContactImplicitIntegrator).
  Integrator integrator = Integrator::LinearlyImplicitEuler;
  ContactModel contactModel = ContactModel::Analytic;
  ArmatureSolve armatureSolve = ArmatureSolve::PerStep;
  /// A step that starts where the frame's sensors evaluated the dynamics (forward, or inverse: see
  /// Plant::sensesFromForces) takes its first derivatives from that evaluation, corrected for the new joint torques (the dynamics are linear in
  /// them): one Simbody evaluation less per frame, the same result to rounding (scenario
  /// plant.reuse_sensed_dynamics; false: the previous path).
  bool reuseSensedDynamics = true;
  /// The contact-implicit Euler's steps between frames take their right side f - c from Simbody's inverse
  /// dynamics (no articulated-body forward dynamics; plant_implicit.cpp) on a robot alone (scenario
  /// plant.inverse_dynamics; false: Simbody's forward dynamics, the session-15 path). Since session 19 the
  /// frames' sensed accelerations too (Plant::sensesFromForces).
  bool inverseDynamicsStart = true;
  /// Each force sensor reads Simbody's reaction of a massless plate welded at its frame, the sensor's
  /// spheres on the plate (scenario plant.sensor_plates; the session-16 path and the reference of the
  /// default: the contacts' wrench summed about the sensor frame, four bodies fewer).
  bool sensorPlates = false;
  /// Links on fixed joints are part of their parent's Simbody body, as dmc::Model merges them (scenario
  /// plant.merge_fixed_links; false: a welded body each, the session-16 path).
  bool mergeFixedLinks = true;
  bool ground = true;
  double groundHeight = 0.0;
  TableParams table;
  /// The robot's covers are rubber-like (1e7 Pa); the environment is the harder default.
  ContactMaterialParams robotMaterial{1e7}, environmentMaterial;
  double transitionVelocity = 0.01;  ///< m/s, Stribeck stiction-to-sliding transition
  std::vector<Disturbance> disturbances;
  std::vector<PendulumParams> pendulums;
  std::vector<SensorPlane> sensorPlanes;
};

/// What an IMU would read if it were perfect (IMU frame axes).
struct ImuTruth {
  Vec3 specificForce = Vec3::Zero();    ///< a - g of the IMU point, m/s^2 (what an accelerometer senses)
  Vec3 angularVelocity = Vec3::Zero();  ///< rad/s
  Mat3 rotation = Mat3::Identity();     ///< IMU frame in the world
  Vec3 position = Vec3::Zero();         ///< IMU origin in the world, m
  Vec3 velocity = Vec3::Zero();         ///< of the IMU origin, world axes, m/s
};

/// The true wrench of one group of contact spheres (a named contact, or spheres with no named contact).
struct ContactTruth {
  Vec3 force = Vec3::Zero();   ///< world axes
  Vec3 moment = Vec3::Zero();  ///< about the contact frame origin (world origin for unnamed), world axes
  int activePoints = 0;        ///< sphere contacts touching now
};

class Plant {
 public:
  /// Force sensors read the wrench of the contacts they measure (their contact's spheres and their sensor
  /// plane), summed about the sensor frame: what a massless plate at the sensor frame, carrying those
  /// spheres, would transmit. With SceneParams::sensorPlates that plate is built (a massless body welded
  /// to the link) and the reading is Simbody's weld reaction instead: the independent reference the sums
  /// are tested against (four bodies more in every realization). The mass beyond a real sensor (the hand,
  /// the sole plate) is merged into the link here, i.e. the readings are those of a sensor whose
  /// distal-mass offset has been calibrated out.
  /// `urdf` must be the URDF `model` was loaded from (dmc::urdf::resolveUrdfPath of its side file).
  /// With `reflectedRotorInertia`, each joint with motor data gets gear_ratio^2 * rotor_inertia as armature
  /// (see the top of this file). `errors`: the plant's links' inertial errors and payloads and the table's
  /// offset (the rest of PlantErrors is the Cosim's); the default is the nominal plant.
  Plant(const Model& model, const UrdfDocument& urdf, const SceneParams& scene, double mechanicalStep,
        bool reflectedRotorInertia = true, const PlantErrors& errors = {});
  /// The same, reading the URDF file now.
  Plant(const Model& model, const std::string& urdfPath, const SceneParams& scene, double mechanicalStep,
        bool reflectedRotorInertia = true, const PlantErrors& errors = {})
      : Plant(model, UrdfDocument::read(urdfPath), scene, mechanicalStep, reflectedRotorInertia, errors) {}

  /// Set the whole state (dmc conventions); restarts the integrator at time t.
  void setState(const VecX& q, const VecX& v, double t = 0.0);
  void getState(VecX& q, VecX& v) const;
  double time() const;
  double step() const { return h_; }
  /// Steps whose first derivatives came from the frame's sensed dynamics (startFromSensed, or the fused
  /// contact-implicit Euler's start from the frame's evaluation: startLinearlyImplicit).
  long startsFromSensed() const { return startsFromSensed_; }
  /// Steps whose first derivatives came from the inverse dynamics at zero acceleration (f - c) and
  /// the plant's own solve, without Simbody's forward dynamics (the contact-implicit Euler on a robot
  /// alone: Plant::setImplicitRhsFromForces).
  long startsFromForces() const { return startsFromForces_; }
  /// Whether the frame's sensors take their accelerations from the inverse dynamics (senseFromForces)
  /// rather than Simbody's forward dynamics: the fused contact-implicit Euler on a robot alone, without plates.
  bool sensesFromForces() const;
  /// Frames whose sensors took their accelerations from the inverse dynamics (senseFromForces).
  long framesSensedFromForces() const { return framesSensedFromForces_; }
  /// Simbody evaluations a step takes when it does not start from the sensed ones: its integrator's stages.
  int evaluationsPerStep() const;

  /// Joint torques (size model.numActuated(), actuated-joint order), held until changed.
  void setJointTorques(const VecX& tau);

  /// Lock every actuated joint at its current angle (tests: a rigid posture on a free-floating root). The
  /// armature does not act on locked joints (they do not accelerate).
  void lockJoints(bool locked);

  /// T^T (f - c) at the current state, dmc coordinates: the applied forces (joint torques, contact, gravity,
  /// pushes) less the velocity terms, as the contact-implicit Euler's step and the frames' sensors take them
  /// (no pendulum). For tests: it uses the step's own scratch, all recomputed from the current state.
  VecX forcesLessBias();

  /// The generalized accelerations at the current state in Simbody's u order, armature included.
  const SimTK::Vector& udot();
  /// The armature per Simbody u index (zero on the root and unactuated joints).
  const SimTK::Vector& armature() const { return armatureU_; }

  /// Advance one mechanical step.
  void advance();

  /// Contact truth: one entry per model.contacts (named contacts), then one for every other sphere. A
  /// robot sphere against a pendulum counts once (its "active point") like one against the ground.
  const std::vector<ContactTruth>& contacts();
  /// True wrench through each force sensor (model.forceSensors order): what the world beyond the sensor
  /// applies to the robot, sensor axes, moment about the sensor origin, [f; n]: its contacts' forces summed
  /// (with SceneParams::sensorPlates: Simbody's reaction of the weld that holds the sensor's plate).
  const std::vector<Vec6>& forceSensorWrenches();
  /// Perfect IMU readings (model.imus order).
  const std::vector<ImuTruth>& imus();
  /// Sum of the disturbance forces acting over the current step (world), N.
  Vec3 disturbanceForce() const { return disturbanceNow_; }
  /// Pendulum k: world position and velocity of its mass.
  Vec3 pendulumPosition(std::size_t k) const;
  Vec3 pendulumVelocity(std::size_t k) const;
  /// Sum of all contact forces on the robot (world).
  Vec3 totalContactForce();
  /// Mechanical energy of the system: kinetic (links and rotors) + gravitational.
  double energy() const;

  const Model& model() const { return model_; }
  /// The model of the plant's own inertias (model() with the plant errors' link edits and payloads merged
  /// into its bodies): what the armature solve factors. model() itself when there are none.
  const Model& dynamicsModel() const { return dyn_ ? *dyn_ : model_; }
  const SimbodyTree& tree() const { return *tree_; }
  /// The analytic contact element (nullptr on the mesh path).
  const AnalyticContact* analyticContact() const { return analytic_; }
  /// Per-stage timing of advance() and of the truth queries into `p` (kept by the caller; nullptr: off).
  void setProfile(StepProfile* p) {
    profile_ = p;
    if (analytic_) analytic_->setProfile(p);
  }
  /// Simbody's state of the plant. Its gravity element is switched off while the step takes its dynamics
  /// from the inverse dynamics (forcesLessBias: gravity is dmc's RNEA's there): a caller that asks Simbody
  /// itself for forces or accelerations at it sets the element's magnitude on a copy first
  /// (simbodyGravityOn() says which it is).
  const SimTK::State& state() const;
  bool simbodyGravityOn() const { return simbodyGravityOn_; }

 private:
  void applyMassErrors(const PlantErrors& e);
  void findBodyOwners();
  void attachContactGeometry(const SceneParams& scene);
  // attachContactGeometry's steps.
  std::vector<bool> sensorsWithPlanes(const SceneParams& scene) const;
  void addSensorFrames();
  void addRobotSpheres(const std::vector<bool>& planeOnSensor);
  void addSensorPlanes(const SceneParams& scene);
  void addPendulums(const SceneParams& scene);
  void addEnvironment(const SceneParams& scene);
  /// One contact sphere: a site of the analytic element, or a Simbody contact surface (mesh path).
  /// `sensor`: the force sensor whose reading the site's contacts load (-1: none).
  void addSite(const ContactSite& site, int group, Index dmcBody = kInvalidIndex, int sensor = -1);
  void updateContactsSimbody();
  void updateContactsAnalytic();
  /// Site k's contact force (world; acting at `point`, plus a pure moment) into its group's truth and,
  /// without plates, its sensor's wrench: both summed about the world origin (shifted by finishTruth).
  void addSiteForce(int k, const Vec3& point, const Vec3& force, const Vec3& pureMoment);
  void finishTruth();
  void updateContacts();
  void realizeAccelerations();
  void senseFromForces();
  const SimTK::MobilizedBody& imuBody(std::size_t k) const;
  /// IMU k's origin in its Simbody body (the station of its frame).
  SimTK::Vec3 imuStation(std::size_t k) const;
  void setImu(std::size_t k, const Vec3& a);
  void applyDisturbances(double t);

  const Model& model_;
  std::unique_ptr<Model> dyn_;  ///< model_ with the plant's inertias; null: model_'s are the plant's
  std::unique_ptr<SimbodyTree> tree_;
  std::unique_ptr<SimTK::ContactTrackerSubsystem> tracker_;      ///< mesh path only
  std::unique_ptr<SimTK::CompliantContactSubsystem> contact_;    ///< mesh path only
  AnalyticContact* analytic_ = nullptr;  ///< analytic path: the element (owned by its Force::Custom)
  SimTK::ContactCliqueId robotClique_, environmentClique_;  ///< mesh path
  std::unique_ptr<SimTK::Force::DiscreteForces> torques_;
  std::unique_ptr<StateMap> map_;
  /// Simbody's evaluation at s: Velocity, Dynamics and Acceleration, each timed as its stage.
  void realizeDerivatives(SimTK::State& s);
  /// The derivatives at s; `factor`: (re)factor M + D at s first (else the last factorization is used).
  void derivatives(SimTK::State& s, SimTK::Vector& qdot, SimTK::Vector& udot, bool factor);
  /// udot (Simbody's, without the rotors) += the rotor inertias' correction, with the current factorization.
  void addArmatureCorrection(const SimTK::State& s, SimTK::Vector& udot);
  /// rhs_ = the correction x of Simbody's udot (dmc coordinates), with the current factorization.
  void solveArmatureCorrection(const SimTK::Vector& udot);
  void setArmatureRhs(const SimTK::Vector& udot);
  /// data_.M = M + D and data_.J at s (crba). `stepState`: s is state_ at a step boundary (reused there),
  /// not a Runge-Kutta stage.
  void updateMassMatrix(const SimTK::State& s, bool stepState);
  /// data_.Mfactor = the tree factor of M + D at s (the matrix itself reused at a step state).
  void factorArmature(const SimTK::State& s, bool stepState);
  /// udot += rhs_ (dmc coordinates), mapped into Simbody's u (the root block rotated).
  void addCorrection(const SimTK::State& s, SimTK::Vector& udot) const;
  // Simbody's u against dmc's v on the robot: u = T v, T the root block's rotation R (Simbody's root u is
  // [w; v] in ground, dmc's v is [v; w] in the root frame) and the identity on the joints.
  /// v = T^T u.
  void toDmcV(const Mat3& R, const SimTK::Vector& u, VecX& v) const;
  /// u = T v, or u += T v with `add`.
  void toSimbodyU(const Mat3& R, const VecX& v, SimTK::Vector& u, bool add) const;
  bool canStartFromSensed() const;
  void startFromSensed(SimTK::Vector& qdot, SimTK::Vector& udot);
  /// rhs (dmc coordinates) += the joint torques' change since the sensed evaluation (the dynamics are
  /// linear in them).
  void addTorqueChangeSinceSensed(VecX& rhs) const;
  /// Armature joints that are free to move: only then do the rotors change Simbody's accelerations.
  bool rotorsMove() const { return !actuatedU_.empty() && !locked_; }
  void advanceKutta3(double h);
  void advanceSemiImplicit(double h);
  // The contact-implicit integrators (sim/plant_implicit.cpp).
  void collectContactDamping(const SimTK::State& s);
  void assembleImplicitMatrix(double gammaH);
  /// W = I + gammaH A^-1 K at the step state s (no touching robot pair: W = I; locked joints: the root's
  /// block, the robot one rigid body).
  void factorContactImplicit(const SimTK::State& s, double gammaH);
  void solveContactImplicit(SimTK::Vector& x);
  void advanceLinearlyImplicit(double h);
  /// The contact-implicit Euler on a robot whose rotors move: its k1 = W^-1 f in one tree solve
  /// (startLinearlyImplicit), with no factor of M + D itself.
  bool fusedImplicitEuler() const;
  void startLinearlyImplicit(double h);
  /// rhs_ = (M + D) T^T udot, udot Simbody's u-dot with the rotors (dmc coordinates), from Simbody's
  /// udot_s without them: (M + D) T^T udot = M T^T udot_s + dtau (dtau: the joint torques since the
  /// sensed evaluation, `sensed`).
  void setImplicitRhs(const SimTK::Vector& udotS, bool sensed);
  void setImplicitRhsFromForces(SimTK::State& s);
  void forcesLessBias(const SimTK::State& s, VecX& out);
  /// Simbody's gravity element on or off in state_, which s must be (see setSimbodyGravity in plant.cpp).
  void setSimbodyGravity(const SimTK::State& s, bool on);
  /// Gravity's potential energy at s (realized to Position), as Simbody's gravity element defines it.
  double gravityPotentialEnergy(const SimTK::State& s) const;
  void advanceRosenbrock2(double h);
  void normalizeRootQuaternion(SimTK::State& s) const;

  SimTK::State state_;
  double h_;
  bool locked_ = false;
  bool simbodyGravityOn_ = true;  ///< state_'s gravity element at its magnitude (else at 0)
  SimTK::Vector armatureU_;  ///< per u
  std::vector<int> actuatedU_, actuatedV_;  ///< Simbody u index and dmc v index of each armature joint
  Data data_;  ///< dmc mass matrix and its tree factor for the armature solve (M verified against Simbody's to 1e-15)
  long serial_ = 0;           ///< the step state's identity: counts steps, new states and lock changes
  long massSerial_ = -1;      ///< data_.M holds (M + D), data_.J the Jacobians, of the step state with this serial
  long factoredSerial_ = -1;  ///< data_.Mfactor holds (M + D) of the step state with this serial
  // The frame's sensed forward dynamics (realizeAccelerations, without sensesFromForces), reused by the
  // step that starts at that state (startFromSensed): Simbody's udot, the mobility forces then, and
  // whether a body force acted.
  SimTK::Vector sensedUdot_, sensedMobility_;
  // Or, sensed from the inverse dynamics (senseFromForces): T^T (f - c) in dmc coordinates (sensedRhs_).
  bool sensedFromForces_ = false;
  VecX sensedRhs_;
  VecX imuVdot_;  ///< dmc's vdot at the frame (the IMUs' accelerations)
  long sensedSerial_ = -1;
  bool sensedBodyForces_ = false, bodyForcesActive_ = false;
  long startsFromSensed_ = 0, startsFromForces_ = 0, framesSensedFromForces_ = 0;
  VecX qd_, vd_, rhs_;
  SimTK::Vector q0_, u0_, k1q_, k1u_, k2q_, k2u_, k3q_, k3u_, udot_;
  // forcesLessBias's: each Simbody body's dmc body (the one it is part of: a plate's or a welded link's
  // parent's; kInvalidIndex for Ground and pendulums), the applied wrenches per dmc body (world axes, about
  // its origin), Simbody's udot = 0 in dmc coordinates, and the RNEA's own data.
  std::vector<Index> bodyOwner_;
  std::vector<bool> ownBody_;       ///< per Simbody body: it is its dmc body's own (the same origin)
  std::vector<Force> bodyWrench_;
  VecX udotZeroInDmc_;
  Data bias_;
  std::vector<ContactSite> sites_;  ///< every contact sphere (robot, sensor planes, pendulums)
  std::vector<int> siteGroup_;      ///< per site: its contact group (-1: not the robot's)
  std::vector<SimTK::MobilizedBodyIndex> groupBody_;  ///< per named contact: the body of its frame
  std::vector<int> surfaceOrdinal_;  ///< mesh path, per site: its surface on its body
  std::vector<SimTK::ContactSurfaceIndex> surfaceIndex_;  ///< mesh path, per site
  std::vector<SiteContact> pairs_;  ///< analytic path: the truth's scratch
  // The contact-implicit step's scratch (plant_implicit.cpp), sized once: the touching pairs, each dmc
  // body's 6 x 6 damping on its world-origin twist, the bodies damped now, one body's coordinates, and
  // A + gamma h K with its tree factor.
  std::vector<SiteContact> dampingPairs_;
  std::vector<Mat6, Eigen::aligned_allocator<Mat6>> bodyDamping_;
  std::vector<Index> dampedBodies_;
  std::vector<int> supportColumns_;
  std::vector<Index> siteDmcBody_;  ///< per site: the dmc body of a robot sphere, kInvalidIndex otherwise
  MatX implicitMatrix_, implicitFactor_;  ///< A + gamma h K (its lower triangle: what the factors read), its tree factor
  Eigen::LLT<Mat6> rootFactor_;  ///< locked joints: the root block's
  VecX implicitV_;
  Mat3 rootRotation_ = Mat3::Identity();
  bool implicitActive_ = false;
  std::vector<ContactTruth> truth_;
  double truthTime_ = -1.0;
  std::vector<SimTK::MobilizedBodyIndex> plates_;  ///< per force sensor, with SceneParams::sensorPlates
  std::vector<SimTK::MobilizedBodyIndex> sensorBody_;  ///< per force sensor: its link's body, or its plate
  std::vector<int> siteSensor_;  ///< per site: the force sensor it loads (-1: none)
  std::vector<Vec6> sensorWrench_;
  std::vector<ImuTruth> imu_;
  Mat6X imuJacobian_;  ///< an IMU frame's Jacobian (world axes), for the rotors' share of its acceleration
  double accelTime_ = -1.0;
  SceneParams scene_;
  std::vector<SimTK::MobilizedBodyIndex> disturbanceBody_;
  std::vector<Vec3> disturbanceStation_;  ///< in the Simbody body of the link
  std::vector<SimTK::MobilizedBodyIndex> pendulum_;
  Vec3 disturbanceNow_ = Vec3::Zero();
  SimTK::Vector_<SimTK::SpatialVec> bodyForces_;  ///< the disturbances' body forces, reused every step
  SimTK::Vector mobilityForces_;
  StepProfile* profile_ = nullptr;
};

}  // namespace dmc::sim
