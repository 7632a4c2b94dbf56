// The co-simulation loop: the Simbody plant at a coarse fixed mechanical step, and per joint an actuator
// model and the real firmware (firmware/, host build) ticking at 40 kHz in between; the whole-body layer is
// called at the frame rate, and commands and states cross as the firmware's binary frames.
//
// Multi-rate coupling: within one mechanical step the joint angles seen by the encoders are extrapolated
// linearly from the step's start state, the electrical dynamics and the firmware run tick by tick, and the
// average joint torque of the step is applied to the plant over that same step.
#pragma once

#include "actuator.hpp"
#include "plant.hpp"
#include "sensors.hpp"

extern "C" {
#include "dmc_fw/config_host.h"
#include "dmc_fw/protocol.h"
}

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

namespace dmc::sim {

struct CosimParams {
  double tickRate = 40000.0;         ///< firmware / electrical rate, Hz
  int ticksPerMechanicalStep = 20;   ///< 0.5 ms mechanics at 40 kHz
  int ticksPerFrame = 80;            ///< 500 Hz whole-body layer
  int commandLatencyTicks = 1;       ///< command frames reach the joints this many ticks after they are sent
  std::uint64_t seed = 1;
  double coulombFriction = 2.0;      ///< Nm at each joint (gear)
  double viscousFriction = 1.0;      ///< Nm s/rad at each joint
  /// The firmware's friction compensation is configured with this fraction of the gear friction (what an
  /// identification would leave as a safe margin), a linear zone of `frictionCompBand` rad/s on the
  /// Coulomb term, and a bound of the compensation at 2 rad/s. Active only when a command asks for it.
  double frictionCompFraction = 0.8;
  double frictionCompBand = 0.05;
  double adcNoiseCounts = 0.5;
  SensorNoise sensors;               ///< F/T and IMU noise
  /// How the plant, its sensors and the bus differ from the model (drawn: see drawPlantErrors); default none.
  PlantErrors errors;
};

/// `value` clamped to [lo, hi] and to what Q(fracBits) holds, into `out` (dmc_fw_to_q refuses what is out of
/// its range and leaves `out` alone, which a zeroed command would send as 0); false (out untouched) when
/// it is not finite. One count inside int32's rails: the firmware rejects a field at INT32_MIN / INT32_MAX
/// as a sender's NaN, so an unbounded limit (an infinite URDF effort) must not saturate onto a rail.
inline bool saturatedToQ(double value, double lo, double hi, int fracBits, int32_t& out) {
  if (!std::isfinite(value)) return false;
  const double top = std::ldexp(static_cast<double>(INT32_MAX - 1), -fracBits);
  const double bottom = std::ldexp(static_cast<double>(INT32_MIN + 1), -fracBits);
  const double v = std::min(top, std::max(bottom, std::min(hi, std::max(lo, value))));
  return dmc_fw_to_q(v, fracBits, &out) == 0;
}

/// The whole-body layer's side of the loop, called once per frame.
class WholeBodyLayer {
 public:
  virtual ~WholeBodyLayer() = default;
  /// `joints`: the decoded state frames, one per actuated joint in actuated order; `sensors`: the F/T
  /// sensors and IMUs sampled now; fill `commands` (same order as `joints`; seq is set by the co-simulation).
  virtual void update(double t, const std::vector<dmc_fw_state_frame>& joints, const SensorReadings& sensors,
                      std::vector<dmc_fw_command>& commands) = 0;
};

class Cosim {
 public:
  /// `urdf` must be the URDF `model` was loaded from (the plant's Simbody tree is built from it).
  Cosim(const Model& model, const UrdfDocument& urdf, const SceneParams& scene, const CosimParams& params);
  /// The same, reading the URDF file now.
  Cosim(const Model& model, const std::string& urdfPath, const SceneParams& scene, const CosimParams& params)
      : Cosim(model, UrdfDocument::read(urdfPath), scene, params) {}

  /// Place the robot and (re)start every firmware instance (OFF, calibrating) at the given state.
  void reset(const VecX& q, const VecX& v);
  /// Advance one mechanical step.
  void step(WholeBodyLayer& wb);
  double time() const { return plant_.time(); }

  Plant& plant() { return plant_; }
  const Plant& plant() const { return plant_; }
  const std::vector<dmc_fw_state>& firmware() const { return fw_; }
  /// The body of each actuated joint (the order of firmware(), actuators() and the frames).
  const std::vector<Index>& jointBodies() const { return joints_; }
  const std::vector<Actuator>& actuators() const { return act_; }
  /// Joint torques applied to the plant over the last mechanical step (actuated order).
  const VecX& appliedTorques() const { return tauApplied_; }
  /// What the whole-body layer was given at the last frame.
  const SensorReadings& sensorReadings() const { return readings_; }
  const std::vector<dmc_fw_state_frame>& stateFrames() const { return stateFrames_; }
  long framesRejected() const;
  /// The angle actuated joint j's encoder read at the last tick, without its zero offset (rad, joint
  /// units): the rotor's for an elastic joint, else the link's.
  double encoderAngle(std::size_t j) const;
  /// Per-stage timing of every step into `p` (kept by the caller; nullptr: off). See step_profile.hpp.
  void setProfile(StepProfile* p) {
    profile_ = p;
    plant_.setProfile(p);
  }
  StepProfile* profile() const { return profile_; }

  /// An elastic joint's drive (plant error: a harmonic drive's flexspline): its rotor is a state of its own,
  /// in joint units (angle, rate; inertia r^2 J_rotor), tied to the link by the spring k and damper d.
  struct ElasticDrive {
    double k = 0.0, d = 0.0, inertia = 0.0;  ///< N m/rad, N m s/rad, kg m^2 (k = 0: a rigid joint)
    double angle = 0.0, rate = 0.0;          ///< rad, rad/s
  };

 private:
  struct InFlight { long deliverTick; int joint; std::array<uint8_t, DMC_FW_COMMAND_FRAME_SIZE> bytes; };
  void frame(WholeBodyLayer& wb);
  void sendCommands();
  void deliverCommands();
  /// The bus loses a frame with probability p (draws nothing when p is 0).
  bool lost(double p) { return p > 0.0 && bus_.uniform() < p; }

  const Model& model_;
  CosimParams p_;
  Plant plant_;
  std::vector<Index> joints_;  ///< actuated joint -> body
  std::vector<dmc_fw_config> cfg_;
  std::vector<dmc_fw_state> fw_;
  std::vector<Actuator> act_;
  std::vector<dmc_fw_state_frame> stateFrames_;
  std::vector<dmc_fw_command> commands_;
  SensorModel sensors_;
  SensorReadings readings_;
  std::vector<InFlight> inFlight_;  ///< sent, not yet delivered, in send order
  std::vector<long> lastDue_;        ///< per joint: the due tick of its last frame sent (frames stay in order)
  std::vector<uint16_t> seq_;
  long tick_ = 0;
  VecX q_, v_, tauApplied_, tauSum_, friction_;
  VecX qLink_, dqLink_;  ///< per actuated joint: the link's angle and rate at the step's start
  VecX jointInertia_;  ///< per actuated joint: mass-matrix diagonal at the reset posture + armature
  VecX zeroOffset_;    ///< per actuated joint: what its encoder reads beyond the link angle (plant error), rad
  /// Per actuated joint: the link angle its encoder read at the last tick, and the gap between that reading
  /// continued by one tick and this step's start (blended out over the step, Cosim::step), rad.
  VecX lastRead_, readGap_;
  std::vector<ElasticDrive> drive_;
  std::vector<dmc_fw_inputs> fwIn_;    ///< per joint: this tick's sensor samples
  std::vector<dmc_fw_outputs> fwOut_;  ///< per joint: this tick's bridge command
  void tickJoints(double blend, double dt, double elapsed);
  double rotorTick(std::size_t j, double dt, double qLink);
  void checkElasticLinkMode(std::size_t j, double linkInertia) const;
  Gaussian bus_;       ///< the bus's frame losses and latency jitter (a generator of their own)
  StepProfile* profile_ = nullptr;
};

}  // namespace dmc::sim
