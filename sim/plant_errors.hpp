// Plant errors (scenario section `plant_errors:`): how the simulated robot, its sensors and its bus differ
// from the description the controller uses. Only the Simbody plant, the actuator and sensor models and the
// bus use them; the controller keeps the nominal model. With every value at its default the run is the
// nominal one, bit for bit (an error that changes nothing is not applied at all).
//
// Explicit values are given per link, joint, sensor and IMU; a `budget:` draws every one of them from the
// plant-error seed (uniform within +-bound), and the run's resolved scenario.yaml writes the drawn values out
// explicitly (and no budget), so that the file re-runs the same plant.
//
// Joint elasticity (a harmonic drive's flexspline): an elastic joint's rotor is a state of its own, tied to
// the link by a torsional spring and damper; the encoder sits on the motor shaft and reads the rotor's angle
// (joint units), which differs from the link's by the spring's deflection tau / k.
#pragma once

#include <dmc/model.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace dmc::sim {

/// The largest encoder zero offset (rad) and IMU mounting tilt (rad, rotation angle) a plant error may
/// have: calibration and mounting errors, not a different robot. The scenario reader and the budget's
/// draws (drawPlantErrors) both hold to them.
constexpr double kMaxZeroOffset = 0.5, kMaxImuTilt = 0.2;

/// One URDF link's inertial error. A link without mass stays massless (only a payload adds mass).
struct LinkError {
  std::string link;
  double massScale = 1.0;           ///< mass and rotational inertia scaled together (a denser part)
  Vec3 comOffset = Vec3::Zero();    ///< centre of mass moved by this, link frame, m
  double inertiaScale = 1.0;        ///< rotational inertia about the CoM scaled again by this
  bool changesNothing() const { return massScale == 1.0 && inertiaScale == 1.0 && comOffset.isZero(0.0); }
};

/// A point mass rigidly fixed to a link (a battery, a cable bundle, a tool), m in the link frame.
struct Payload {
  std::string link;
  double mass = 0.0;            ///< kg, > 0
  Vec3 point = Vec3::Zero();    ///< link frame, m
};

/// One actuated joint's errors.
struct JointError {
  std::string joint;
  /// rad: the encoder (and the firmware's start-up angle) reads link angle + this -- a calibration error.
  double zeroOffset = 0.0;
  double frictionScale = 1.0;   ///< the gear's Coulomb and viscous friction scaled by this
  /// N m/rad at the joint: the stiffness between rotor and link; 0: rigid (the rotor inertia is the link's).
  double stiffness = 0.0;
  double damping = 0.0;         ///< N m s/rad at the joint, across the spring (only with a stiffness)
  bool elastic() const { return stiffness > 0.0; }
};

/// One force/torque sensor's gain error: reading = gain .* true (per axis, [fx fy fz nx ny nz]) + bias.
struct ForceSensorError {
  std::string sensor;
  Vec6 gain = Vec6::Ones();
};

/// One IMU's mounting error: the sensor's axes are the IMU frame rotated by exp(tilt) (rotation vector, rad).
struct ImuError {
  std::string imu;
  Vec3 tilt = Vec3::Zero();
};

/// Bounds a budget draws from: each value uniform within +-bound (scales: 1 +- bound), per link, joint,
/// sensor or axis. Zero: not drawn.
struct ErrorBudget {
  double massScale = 0.0;       ///< per link (relative)
  double comOffset = 0.0;       ///< per link and axis, m
  double inertiaScale = 0.0;    ///< per link (relative)
  double jointOffset = 0.0;     ///< per joint, rad
  double frictionScale = 0.0;   ///< per joint (relative)
  double ftGain = 0.0;          ///< per sensor axis (relative)
  double imuTilt = 0.0;         ///< per IMU axis, rad
  Vec3 tableOffset = Vec3::Zero();  ///< per axis, m
  bool empty() const {
    return massScale == 0 && comOffset == 0 && inertiaScale == 0 && jointOffset == 0 && frictionScale == 0 &&
           ftGain == 0 && imuTilt == 0 && tableOffset.isZero(0.0);
  }
};

struct PlantErrors {
  /// Seed of the budget's draws and of the drifts and frame losses; 0: the scenario's seed.
  std::uint64_t seed = 0;
  double massScale = 1.0;            ///< every link (before its own entry)
  std::vector<LinkError> links;
  std::vector<Payload> payloads;
  double frictionScale = 1.0;        ///< every joint (before its own entry)
  /// Every joint's elasticity (N m/rad, N m s/rad) where its own entry gives no stiffness; 0: rigid.
  double jointStiffness = 0.0, jointDamping = 0.0;
  std::vector<JointError> joints;
  std::vector<ForceSensorError> forceSensors;
  /// F/T bias drift after the start-up calibration: a random walk, N/sqrt(s) and N m/sqrt(s) per axis.
  double ftForceWalk = 0.0, ftMomentWalk = 0.0;
  /// IMU bias drift on top of the constant bias: random walks, (m/s^2)/sqrt(s) and (rad/s)/sqrt(s) per axis.
  double accelBiasWalk = 0.0, gyroBiasWalk = 0.0;
  std::vector<ImuError> imus;
  /// The real table's top is here relative to where the controller (and the initial posture) believe it, m.
  Vec3 tableOffset = Vec3::Zero();
  /// Bus: the probability that a command frame (to one joint) or a state frame (from one joint) is lost,
  /// and up to this many ticks of extra latency per command frame (uniform; frames stay in order).
  double commandLoss = 0.0, stateLoss = 0.0;
  int latencyJitterTicks = 0;
  ErrorBudget budget;

  /// No error at all (and no budget): the nominal plant.
  bool nominal() const {
    return massScale == 1.0 && links.empty() && payloads.empty() && frictionScale == 1.0 && jointStiffness == 0 &&
           jointDamping == 0 && joints.empty() &&
           forceSensors.empty() && imus.empty() && ftForceWalk == 0 && ftMomentWalk == 0 && accelBiasWalk == 0 &&
           gyroBiasWalk == 0 && tableOffset.isZero(0.0) && commandLoss == 0 && stateLoss == 0 &&
           latencyJitterTicks == 0 && budget.empty();
  }
  /// The seed the draws use (the scenario's when 0).
  std::uint64_t seedOr(std::uint64_t scenarioSeed) const { return seed ? seed : scenarioSeed; }
  /// The explicit per-link error of `link` with the global scale applied (massScale x its own).
  LinkError linkError(const std::string& link) const;
  /// The same for a joint (frictionScale x its own; the global elasticity unless it has a stiffness).
  JointError jointError(const std::string& joint) const;
  Vec6 ftGain(const std::string& sensor) const;
  Vec3 imuTilt(const std::string& imu) const;
};

/// A copy with the budget drawn (from seedOr(scenarioSeed)) into explicit entries for every link frame,
/// actuated joint, force sensor and IMU of `model`, multiplying (scales) or adding to (offsets) the explicit
/// ones; the budget of the copy is empty. Without a budget: `e` itself. A draw beyond kMaxZeroOffset or
/// kMaxImuTilt (explicit value + bound) is a ConfigError naming the entry (`where`: the scenario file).
PlantErrors drawPlantErrors(const Model& model, const PlantErrors& e, std::uint64_t scenarioSeed,
                            const std::string& where = "plant_errors");

/// Names every entry uses that `model` does not have: "plant_errors.links.X: the robot has no link 'X'"
/// (empty: all known). Links are model frames of type Link (every URDF link).
std::vector<std::string> unknownPlantErrorNames(const Model& model, const PlantErrors& e);

}  // namespace dmc::sim
