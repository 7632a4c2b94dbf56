// Model: the immutable description of a robot's kinematic tree, inertias, limits, actuators, sensors and
// contact surfaces. Built once (ModelBuilder, or dmc::urdf::loadRobot); algorithms never modify it.
//
// Body ordering: bodies are numbered in depth-first pre-order from the root (body 0), so the bodies of the
// subtree of body i are exactly i .. subtreeEnd[i]-1, and their velocity indices are contiguous too.
// A body is a set of links rigidly connected by fixed joints (merged at build time); its frame is the
// frame of the link that the moving joint (or the root) attaches to.
#pragma once

#include <dmc/errors.hpp>
#include <dmc/spatial.hpp>

#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace dmc {

using Index = int;
constexpr Index kInvalidIndex = -1;


/// The joint that connects a body to its parent. FreeFlyer and Fixed occur only at the root.
enum class JointType : unsigned char { FreeFlyer, Fixed, Revolute, Prismatic };

/// Actuator data of one joint (SI). Present only when a side file describes the joint's motor.
struct MotorData {
  bool present = false;
  std::string type;              ///< motor type name from the side file
  double torque_constant = 0.0;  ///< Kt, Nm/A (equals the back-EMF constant, V s/rad)
  double rotor_inertia = 0.0;    ///< kg m^2, at the motor shaft
  double resistance = 0.0;       ///< ohm, terminal
  double inductance = 0.0;       ///< H, terminal
  double bus_voltage = 0.0;      ///< V, nominal driver supply
  double gear_ratio = 0.0;       ///< motor turns per joint turn
  /// Rotor inertia seen at the joint.
  double reflectedInertia() const { return gear_ratio * gear_ratio * rotor_inertia; }
  /// Motor current that produces a joint torque (ideal gear).
  double currentForTorque(double tau) const { return tau / (torque_constant * gear_ratio); }
};

enum class FrameType : unsigned char { Link, Sensor, Imu, Contact };

/// A frame rigidly attached to a body.
struct Frame {
  std::string name;
  Index body = kInvalidIndex;
  SE3 placement;  ///< placement of the frame in the body frame
  FrameType type = FrameType::Link;
};

/// 6-axis force/torque sensor: it measures the wrench that the rest of the world applies to the robot
/// beyond the sensor, expressed in the sensor frame (moment about the sensor origin).
struct ForceSensor {
  std::string name;
  Index frame = kInvalidIndex;
};

struct Imu {
  std::string name;
  Index frame = kInvalidIndex;
};

/// A planned contact surface: a rectangle in the x-y plane of its frame, z pointing from the environment
/// into the robot (see docs/robot-description.md).
struct ContactSurface {
  std::string name;
  Index frame = kInvalidIndex;
  double size_x = 0.0, size_y = 0.0;  ///< m, full side lengths
  Index sensor = kInvalidIndex;       ///< force sensor that measures this contact, or kInvalidIndex
  /// N: the most normal force the limb behind this contact may be asked to carry (side file
  /// `max_normal_force`; unlimited by default). Every distribution of the contact's force -- the static
  /// plan, the keyframe planner and OnlineSystem -- caps its f_z bound with it (limitFz), so a weak limb
  /// (a small robot's arm) is not given an equal share of the weight that its joints cannot hold.
  double maxNormalForce = std::numeric_limits<double>::infinity();
  bool sensed() const { return sensor != kInvalidIndex; }
  /// A distribution's f_z upper bound for this contact: `planned`, capped by maxNormalForce. A NaN stays
  /// NaN (the distribution refuses it) rather than becoming maxNormalForce.
  double limitFz(double planned) const { return planned > maxNormalForce ? maxNormalForce : planned; }
};

/// Simulator contact geometry: a sphere fixed to a body.
struct ContactSphere {
  Index body = kInvalidIndex;
  Vec3 center = Vec3::Zero();  ///< in the body frame
  double radius = 0.0;
};

/// A named posture from the side file (`postures:`), e.g. `sitting`: joint values plus, for a posture on
/// a table, the bodies that rest on its top and a hand reach solved against it. The simulator places the
/// robot from it (sim/posture.cpp); the library only carries it, so no robot's joint names live in code.
struct NamedPosture {
  /// A joint of the posture: the body whose joint it is, and its value (rad or m), or in a reach its
  /// coefficient and offset.
  struct JointValue {
    Index body = kInvalidIndex;
    double value = 0.0;
    double offset = 0.0;
  };
  /// Hands on the table top: each joint = coefficient * s + offset, s in [lo, hi] by bisection so that the
  /// lowest contact sphere of `bodies` rests on the top. Empty `bodies`: no reach.
  struct Reach {
    std::vector<Index> bodies;
    std::vector<JointValue> joints;
    double lo = 0.0, hi = 0.0;  ///< range of s
  };
  std::string name;
  std::vector<JointValue> joints;  ///< fixed joint values of the posture
  std::vector<Index> seatBodies;   ///< bodies whose contact spheres (and the root's) rest on the table top
  Index overhangFrame = kInvalidIndex;  ///< frame placed `overhang` beyond the table's front edge (the knee)
  double overhang = 0.03;  ///< m: how far beyond the front edge the overhang frame's origin is placed
  Reach reach;
};

struct Model {
  std::string name;
  int nq = 0;       ///< configuration size
  int nv = 0;       ///< velocity size
  int nbodies = 0;  ///< bodies including the root

  JointType rootJoint = JointType::FreeFlyer;
  SE3 rootPlacement;  ///< world placement of the root when rootJoint == Fixed

  // Per body (index 0 is the root).
  std::vector<Index> parent;          ///< parent body, kInvalidIndex for the root
  std::vector<JointType> jointType;   ///< joint above the body
  std::vector<SE3> jointPlacement;    ///< joint frame in the parent body frame (at q = 0)
  std::vector<Vec3> jointAxis;        ///< unit axis in the body frame (revolute / prismatic)
  /// Derived from jointAxis / jointPlacement for speed: 0, 1, 2 when the axis is +-x, +-y, +-z (sign in
  /// jointAxisSign), 3 otherwise; and whether the joint placement is a pure translation.
  std::vector<unsigned char> jointAxisKind;
  std::vector<double> jointAxisSign;
  std::vector<unsigned char> jointPlacementIsTranslation;
  std::vector<int> idxQ, idxV, jointNv;
  std::vector<Index> subtreeEnd;      ///< one past the last body of the subtree
  std::vector<Inertia> inertia;       ///< body inertia in the body frame (fixed links merged)
  std::vector<std::string> bodyNames; ///< the link that defines the body frame
  std::vector<std::string> jointNames;///< joint above the body ("root_joint" for the root)
  std::vector<MotorData> motors;      ///< per body: the motor of the joint above it
  /// The actuated joints: the bodies whose joint has one dof (isActuated: revolute or prismatic), in body
  /// order. Actuated joint j, the j-th entry of every per-joint vector (measurements, commands, gains,
  /// planned torques), is the joint above body actuated[j]: angle q[idxQ[actuated[j]]], rate
  /// v[idxV[actuated[j]]] (= v[actuatedOffset() + j]). Filled once by ModelBuilder.
  std::vector<Index> actuated;

  // Per configuration / velocity coordinate.
  VecX lowerPositionLimit, upperPositionLimit;  ///< size nq (free flyer: -inf / +inf)
  VecX velocityLimit, effortLimit;              ///< size nv (free flyer: +inf)

  std::vector<Frame> frames;  ///< every link, sensor, IMU and contact frame
  std::vector<ForceSensor> forceSensors;
  std::vector<Imu> imus;
  std::vector<ContactSurface> contacts;
  std::vector<ContactSphere> contactSpheres;
  std::vector<NamedPosture> postures;  ///< side file `postures:`, in file order

  Vec3 gravity = Vec3(0.0, 0.0, -9.80665);

  /// Recompute the derived joint classification (call after editing jointAxis or jointPlacement).
  void classifyJoints() {
    jointAxisKind.assign(nbodies, 3);
    jointAxisSign.assign(nbodies, 1.0);
    jointPlacementIsTranslation.assign(nbodies, 0);
    for (int b = 0; b < nbodies; ++b) {
      for (int k = 0; k < 3; ++k) {
        for (double sg : {1.0, -1.0}) {
          if ((jointAxis[b] - sg * Vec3::Unit(k)).cwiseAbs().maxCoeff() == 0.0) {
            jointAxisKind[b] = static_cast<unsigned char>(k);
            jointAxisSign[b] = sg;
          }
        }
      }
      jointPlacementIsTranslation[b] = jointPlacement[b].R == Mat3::Identity() ? 1 : 0;
    }
  }

  bool hasFreeFlyer() const { return rootJoint == JointType::FreeFlyer; }
  /// Number of actuated joints (all non-root joints with one DOF).
  int numActuated() const { return nv - (hasFreeFlyer() ? 6 : 0); }
  /// First velocity index of the actuated joints.
  int actuatedOffset() const { return hasFreeFlyer() ? 6 : 0; }

  double totalMass() const {
    double m = 0.0;
    for (const auto& I : inertia) m += I.mass;
    return m;
  }

  /// The one-dof test behind `actuated`: the joint above body b is revolute or prismatic (one coordinate).
  bool isActuated(Index b) const { return jointNv[b] == 1; }

  /// The names a model gives, one kind each (see find).
  enum class NameKind { Body, Joint, Frame, Contact, ForceSensor, Imu, Posture };

  /// Index of the element of that kind and name (body: its link name; joint: the joint above the body,
  /// "root_joint" for the root; frame: model.frames; contact, force sensor, IMU, posture: their lists), or
  /// kInvalidIndex. Names are unique per kind (the builder and the loader check it).
  Index find(NameKind kind, const std::string& n) const {
    switch (kind) {
      case NameKind::Body: return indexOf(bodyNames, n);
      case NameKind::Joint: return indexOf(jointNames, n);
      case NameKind::Frame: return indexOfNamed(frames, n);
      case NameKind::Contact: return indexOfNamed(contacts, n);
      case NameKind::ForceSensor: return indexOfNamed(forceSensors, n);
      case NameKind::Imu: return indexOfNamed(imus, n);
      case NameKind::Posture: return indexOfNamed(postures, n);
    }
    return kInvalidIndex;
  }
  bool has(NameKind kind, const std::string& n) const { return find(kind, n) != kInvalidIndex; }
  /// find(), throwing ConfigError "model 'name' has no <kind> 'n'" when there is none (the name comes
  /// from a configuration: a scenario, a motion, a plan; callers that know the file and key should use
  /// find() and say so in their own message).
  Index id(NameKind kind, const std::string& n) const {
    const Index i = find(kind, n);
    if (i == kInvalidIndex) throw ConfigError("model '" + name + "' has no " + kindName(kind) + " '" + n + "'");
    return i;
  }
  static const char* kindName(NameKind kind) {
    switch (kind) {
      case NameKind::Body: return "body";
      case NameKind::Joint: return "joint";
      case NameKind::Frame: return "frame";
      case NameKind::Contact: return "contact";
      case NameKind::ForceSensor: return "force sensor";
      case NameKind::Imu: return "IMU";
      case NameKind::Posture: return "posture";
    }
    return "name";
  }

  // The lookups sim/ and tools/ call, as one-line wrappers of find/id.
  Index bodyId(const std::string& n) const { return id(NameKind::Body, n); }
  Index jointId(const std::string& n) const { return id(NameKind::Joint, n); }
  Index frameId(const std::string& n) const { return id(NameKind::Frame, n); }
  bool hasFrame(const std::string& n) const { return has(NameKind::Frame, n); }
  Index contactId(const std::string& n) const { return id(NameKind::Contact, n); }
  /// The force sensor named n, or kInvalidIndex.
  Index findForceSensor(const std::string& n) const { return find(NameKind::ForceSensor, n); }
  Index forceSensorId(const std::string& n) const { return id(NameKind::ForceSensor, n); }

 private:
  static Index indexOf(const std::vector<std::string>& v, const std::string& n) {
    for (Index i = 0; i < static_cast<Index>(v.size()); ++i)
      if (v[i] == n) return i;
    return kInvalidIndex;
  }
  template <class T>
  static Index indexOfNamed(const std::vector<T>& v, const std::string& n) {
    for (Index i = 0; i < static_cast<Index>(v.size()); ++i)
      if (v[i].name == n) return i;
    return kInvalidIndex;
  }
};

}  // namespace dmc
