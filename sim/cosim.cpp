#include "cosim.hpp"

extern "C" {
#include "dmc_fw/frame_si.h"
}

#include <dmc/errors.hpp>
#include <dmc/crba.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace dmc::sim {
namespace {

int32_t toQ(double v, int frac) {
  int32_t out = 0;
  if (dmc_fw_to_q(v, frac, &out) != 0) throw ConfigError("value " + std::to_string(v) + " does not fit Q" + std::to_string(frac));
  return out;
}

/// The firmware configuration of one joint, from the robot description (SI, then converted).
dmc_fw_physical_config firmwarePhysical(const Model& m, Index b, int jointId, const CosimParams& p) {
  const MotorData& mo = m.motors[b];
  if (!mo.present) throw DescriptionError("joint '" + m.jointNames[b] + "' has no motor data (side file)");
  dmc_fw_physical_config f;
  dmc_fw_physical_defaults(&f);
  f.joint_id = jointId;
  f.tick_rate_hz = p.tickRate;
  f.frame_rate_hz = p.tickRate / p.ticksPerFrame;
  f.torque_constant = mo.torque_constant;
  f.gear_ratio = mo.gear_ratio;
  f.resistance = mo.resistance;
  f.inductance = mo.inductance;
  const double effort = m.effortLimit[m.idxV[b]];
  f.torque_max = std::isfinite(effort) ? effort : 100.0;
  f.current_max = mo.currentForTorque(f.torque_max);
  f.current_trip = 1.1 * f.current_max;
  f.current_continuous = 0.3 * f.current_max;
  f.i2t_limit = 0.5 * (f.current_max * f.current_max - f.current_continuous * f.current_continuous);
  f.i2t_trip = 2.0 * f.i2t_limit;
  f.adc_amp_per_count = 2.4 * f.current_trip / 4096.0;  // +-1.2 trip over 12 bits
  f.vbus_volt_per_count = 100.0 / 4096.0;
  f.vbus_min = 0.5 * mo.bus_voltage;
  f.vbus_max = std::min(119.0, 1.2 * mo.bus_voltage);
  const int iq = m.idxQ[b];
  f.q_min = std::isfinite(m.lowerPositionLimit[iq]) ? m.lowerPositionLimit[iq] : -60.0;
  f.q_max = std::isfinite(m.upperPositionLimit[iq]) ? m.upperPositionLimit[iq] : 60.0;
  const double vel = m.velocityLimit[m.idxV[b]];
  f.dq_max = std::isfinite(vel) ? vel : 20.0;
  f.encoder_max_speed = 2.5 * f.dq_max;
  f.kp_max = 4000.0;
  f.kd_max = 200.0;
  // Bounded by the joint's torque limit, so that a small joint's configuration never fails on it.
  f.friction_comp_coulomb = std::min(f.torque_max, p.frictionCompFraction * p.coulombFriction);
  f.friction_comp_viscous = p.frictionCompFraction * p.viscousFriction;
  f.friction_comp_band = p.frictionCompBand;
  f.friction_comp_max = std::min(f.torque_max, p.frictionCompFraction * (p.coulombFriction + 2.0 * p.viscousFriction));
  // Encoder: the smallest power of two from 4096 counts per motor turn that resolves 5 urad at the joint
  // (the firmware's Q48 angle-per-count field holds at most 7.6 urad): 4096 for JAXON's 240:1 and more,
  // finer for the low-ratio finger and sensor joints.
  f.encoder_counts_per_rev = 4096.0;
  while (2.0 * M_PI / (f.encoder_counts_per_rev * mo.gear_ratio) > 5e-6) f.encoder_counts_per_rev *= 2.0;
  return f;
}

/// Joint b's elastic drive from its plant error (k = 0: rigid). Its rotor needs an inertia, and the tick's
/// semi-implicit Euler needs k dt^2 / J < 1 and d dt / J < 1 (far inside its stability bound).
Cosim::ElasticDrive elasticDrive(const Model& m, Index b, const JointError& je, double dt) {
  Cosim::ElasticDrive e;
  if (!je.elastic()) return e;
  e.k = je.stiffness;
  e.d = je.damping;
  e.inertia = m.motors[b].present ? m.motors[b].reflectedInertia() : 0.0;
  const std::string where = "plant_errors: joint '" + m.jointNames[b] + "': ";
  if (!(e.inertia > 0.0)) throw ConfigError(where + "elasticity needs a rotor inertia (motor data in the side file)");
  if (!(e.k * dt * dt < e.inertia) || !(e.d * dt < e.inertia))
    throw ConfigError(where + "stiffness or damping too high for the 40 kHz rotor integration (k dt^2 and d dt must be below " +
                      std::to_string(e.inertia) + " kg m^2)");
  return e;
}

}  // namespace

Cosim::Cosim(const Model& model, const UrdfDocument& urdf, const SceneParams& scene, const CosimParams& params)
    : model_(model), p_(params),
      plant_(model, urdf, scene, params.ticksPerMechanicalStep / params.tickRate, true, params.errors),
      sensors_(model, params.sensors, params.seed, params.errors) {
  if (p_.ticksPerMechanicalStep < 1 || p_.ticksPerFrame < 1 || p_.commandLatencyTicks < 0 || p_.errors.latencyJitterTicks < 0)
    throw ConfigError("Cosim: tick counts must be positive");
  joints_ = model.actuated;
  const int n = static_cast<int>(joints_.size());
  cfg_.resize(n);
  fw_.resize(n);
  act_.resize(n);
  stateFrames_.resize(n);
  fwIn_.resize(n);
  fwOut_.resize(n);
  commands_.resize(n);
  seq_.assign(n, 0);
  lastDue_.assign(n, 0);
  zeroOffset_ = VecX::Zero(n);
  drive_.assign(static_cast<std::size_t>(n), ElasticDrive{});
  for (int j = 0; j < n; ++j) {
    const JointError je = p_.errors.jointError(model.jointNames[joints_[j]]);
    zeroOffset_[j] = je.zeroOffset;
    drive_[static_cast<std::size_t>(j)] = elasticDrive(model, joints_[j], je, 1.0 / p_.tickRate);
    const dmc_fw_physical_config f = firmwarePhysical(model, joints_[j], j, p_);
    char err[256] = {0};
    if (dmc_fw_config_from_physical(&f, &cfg_[j], err, sizeof err) != 0)
      throw ConfigError("joint '" + model.jointNames[joints_[j]] + "': firmware configuration: " + err);
    ActuatorParams a;
    a.motor = model.motors[joints_[j]];
    // The real gear's friction; the firmware's compensation above keeps the nominal value (what it was told).
    a.coulombFriction = je.frictionScale * p_.coulombFriction;
    a.viscousFriction = je.frictionScale * p_.viscousFriction;
    a.adcAmpPerCount = f.adc_amp_per_count;
    a.adcOffsetCounts = f.adc_offset_counts;
    a.vbusVoltPerCount = f.vbus_volt_per_count;
    a.encoderCountsPerRev = f.encoder_counts_per_rev;
    a.adcNoiseCounts = p_.adcNoiseCounts;
    act_[j] = Actuator(a, p_.seed * 1000003u + static_cast<std::uint64_t>(j));
  }
  tauApplied_ = VecX::Zero(n);
}

void Cosim::reset(const VecX& q, const VecX& v) {
  plant_.setState(q, v);
  {
    const Model& dyn = plant_.dynamicsModel();  // the plant's inertias (plant errors), for its own friction bound
    Data d(dyn);
    crba(dyn, d, q);
    jointInertia_.resize(static_cast<Eigen::Index>(joints_.size()));
    for (std::size_t j = 0; j < joints_.size(); ++j) {
      const double link = d.M(model_.idxV[joints_[j]], model_.idxV[joints_[j]]);
      jointInertia_[static_cast<Eigen::Index>(j)] = link + model_.motors[joints_[j]].reflectedInertia();
      checkElasticLinkMode(j, link);
    }
  }
  tick_ = 0;
  inFlight_.clear();
  lastRead_.resize(static_cast<Eigen::Index>(joints_.size()));
  readGap_ = VecX::Zero(static_cast<Eigen::Index>(joints_.size()));
  for (std::size_t j = 0; j < joints_.size(); ++j) {
    lastRead_[static_cast<Eigen::Index>(j)] = drive_[j].angle = q[model_.idxQ[joints_[j]]];  // an elastic rotor
    drive_[j].rate = v[model_.idxV[joints_[j]]];  // starts with its link, unloaded
  }
  lastDue_.assign(joints_.size(), 0);
  sensors_.reset(model_, p_.seed);
  bus_.reseed(p_.errors.seedOr(p_.seed) ^ 0xb05b05b05b05b05bULL);
  for (std::size_t j = 0; j < joints_.size(); ++j) {
    act_[j] = Actuator(act_[j].params(), p_.seed * 1000003u + j);
    const double qj = q[model_.idxQ[joints_[j]]] + zeroOffset_[static_cast<Eigen::Index>(j)];  // what it reads
    dmc_fw_init(&fw_[j], &cfg_[j], act_[j].encoder(qj), toQ(qj, 24));
    seq_[j] = 0;
  }
  tauApplied_.setZero();
  plant_.setJointTorques(tauApplied_);
}

void Cosim::frame(WholeBodyLayer& wb) {
  uint8_t buf[DMC_FW_STATE_FRAME_SIZE];
  StageScope bus(profile_, StepProfile::BusAndSensors);
  for (std::size_t j = 0; j < joints_.size(); ++j) {
    const size_t n = dmc_fw_write_state(&fw_[j], &cfg_[j], buf, sizeof buf);
    // A lost state frame leaves the layer with the joint's previous one (never the first frame's).
    if (tick_ > 0 && lost(p_.errors.stateLoss)) continue;
    // Over the wire and back: the whole-body layer sees only what the state frame carries.
    if (n == 0 || dmc_fw_decode_state(buf, n, &stateFrames_[j]) != DMC_FW_RX_OK)
      throw std::logic_error("Cosim: a state frame failed to round-trip");
  }
  sensors_.sample(plant_, readings_);
  {
    StageScope layer(profile_, StepProfile::WholeBody);
    wb.update(plant_.time(), stateFrames_, readings_, commands_);
  }
  sendCommands();
}

/// Queues each joint's command frame: sent now, due after the bus latency (plus jitter), or lost. A joint
/// whose frame is lost keeps its last command (the firmware's watchdog decides how long that may last).
void Cosim::sendCommands() {
  const int jitter = p_.errors.latencyJitterTicks;
  for (std::size_t j = 0; j < joints_.size(); ++j) {
    commands_[j].seq = ++seq_[j];
    if (lost(p_.errors.commandLoss)) continue;
    long due = tick_ + p_.commandLatencyTicks;
    if (jitter > 0) due += std::min<long>(jitter, static_cast<long>(bus_.uniform() * (jitter + 1)));
    due = std::max(due, lastDue_[j]);  // a joint's frames arrive in the order they were sent
    lastDue_[j] = due;
    InFlight f{due, static_cast<int>(j), {}};
    dmc_fw_encode_command(&commands_[j], cfg_[j].joint_id, f.bytes.data(), f.bytes.size());
    inFlight_.push_back(f);
  }
}

void Cosim::step(WholeBodyLayer& wb) {
  if (lastRead_.size() != static_cast<Eigen::Index>(joints_.size()))
    throw std::logic_error("Cosim::step: reset() first (it sets the encoders' and rotors' start)");
  plant_.getState(q_, v_);
  const int n = static_cast<int>(joints_.size());
  const double dt = 1.0 / p_.tickRate;
  tauSum_.setZero(n);
  // The joint rates are held over the step: so is the gear friction.
  friction_.resize(n);
  readGap_.resize(n);
  qLink_.resize(n);
  dqLink_.resize(n);
  for (int j = 0; j < n; ++j) {
    const double dq = dqLink_[j] = v_[model_.idxV[joints_[j]]];
    qLink_[j] = q_[model_.idxQ[joints_[j]]];
    friction_[j] = act_[j].frictionTorque(dq, jointInertia_[j] * std::abs(dq) / plant_.step());
    readGap_[j] = lastRead_[j] + dq * dt - qLink_[j];
  }
  const int ticks = p_.ticksPerMechanicalStep;
  for (int k = 0; k < ticks; ++k) {
    if (tick_ % p_.ticksPerFrame == 0) frame(wb);
    deliverCommands();
    StageScope firmware(profile_, StepProfile::Firmware);
    tickJoints(static_cast<double>(ticks - 1 - k) / ticks, dt, k * dt);
    ++tick_;
  }
  tauApplied_ = tauSum_ / p_.ticksPerMechanicalStep;
  plant_.setJointTorques(tauApplied_);
  plant_.advance();
}

/// One tick of every actuated joint in three passes over the joints: sensors, firmware, windings. Each
/// joint's tick is one long dependent chain (current -> ADC -> firmware -> duty -> current); run joint
/// after joint it leaves the CPU waiting on it, while a pass's joints are independent and overlap. Every
/// joint draws from its own noise generator, so the passes change no number.
/// `blend`: the weight of the read gap left at this tick (rigid joints); `elapsed`: since the step's start.
void Cosim::tickJoints(double blend, double dt, double elapsed) {
  const std::size_t n = joints_.size();
  // The per-joint arrays as plain pointers: a store through one Eigen vector would otherwise make the
  // compiler reload every other vector's data pointer at each joint (a fifth of this loop's instructions).
  const double* const qLink = qLink_.data();
  const double* const dqLink = dqLink_.data();
  const double* const gap = readGap_.data();
  const double* const zero = zeroOffset_.data();
  const double* const friction = friction_.data();
  double* const lastRead = lastRead_.data();
  double* const tauSum = tauSum_.data();
  for (std::size_t j = 0; j < n; ++j) {
    double read = drive_[j].angle;  // elastic: the encoder sits on the rotor
    if (drive_[j].k == 0.0) {
      // Rigid: the link's motion (extrapolated over the step), plus what is left of the gap to the last
      // reading's continuation. Without the blend the reading jumps at every step boundary by the step's
      // velocity change times h -- on a light link at an impact more than the firmware's encoder-jump
      // limit (2.5x the joint's rated speed per tick), a fault no real encoder would cause. The gap is
      // O(a h^2) and gone by the step's last tick; with one tick per step there is none (`blend` falls
      // from (n-1)/n to 0 over the step's n ticks).
      read = lastRead[j] = qLink[j] + dqLink[j] * elapsed + blend * gap[j];
    }
    fwIn_[j] = dmc_fw_inputs{act_[j].currentAdc(), act_[j].vbusAdc(), act_[j].encoder(read + zero[j])};
  }
  for (std::size_t j = 0; j < n; ++j) dmc_fw_tick(&fw_[j], &cfg_[j], &fwIn_[j], &fwOut_[j]);
  for (std::size_t j = 0; j < n; ++j) {
    const bool rigid = drive_[j].k == 0.0;
    act_[j].tick(fwOut_[j].pwm_enable != 0, dmc_fw_duty_to_si(fwOut_[j].duty_q15), rigid ? dqLink[j] : drive_[j].rate, dt);
    tauSum[j] += rigid ? act_[j].motorTorque() - friction[j] : rotorTick(j, dt, qLink[j] + dqLink[j] * elapsed);
  }
}

/// The rotor of elastic joint j under its motor, the gear's friction (bounded by what stops it within the
/// tick) and the spring to the link at angle qLink; semi-implicit Euler at the tick (stable: checked at
/// construction). Returns the spring's torque on the link.
double Cosim::rotorTick(std::size_t j, double dt, double qLink) {
  ElasticDrive& e = drive_[j];
  const double dq = dqLink_[static_cast<Eigen::Index>(j)];
  const double spring = e.k * (e.angle - qLink) + e.d * (e.rate - dq);
  const double friction = act_[j].frictionTorque(e.rate, e.inertia * std::abs(e.rate) / dt);
  e.rate += dt * (act_[j].motorTorque() - friction - spring) / e.inertia;
  e.angle += dt * e.rate;
  return spring;
}

/// The spring's torque reaches the link as the step's average, from the link's motion extrapolated over the
/// step: explicit in the link, so the link-side mode sqrt(k / I_link) must stay well inside the step's
/// rate (omega h <= 0.5; I_link: the mass-matrix diagonal at the reset posture, without the rotor). A
/// harmonic drive under a light distal link (a wrist: 1e-3 kg m^2) rings far faster than 0.5 ms resolves.
void Cosim::checkElasticLinkMode(std::size_t j, double linkInertia) const {
  const ElasticDrive& e = drive_[j];
  if (e.k == 0.0) return;
  const double h = plant_.step(), kMax = 0.25 * linkInertia / (h * h);
  if (e.k > kMax)
    throw ConfigError("plant_errors: joint '" + model_.jointNames[joints_[j]] + "': a stiffness of " + std::to_string(e.k) +
                      " N m/rad rings at " + std::to_string(std::sqrt(e.k / linkInertia) / (2 * M_PI)) +
                      " Hz against its link's " + std::to_string(linkInertia) + " kg m^2: the " + std::to_string(1e3 * h) +
                      " ms mechanical step holds at most " + std::to_string(kMax) + " N m/rad");
}

double Cosim::encoderAngle(std::size_t j) const {
  const ElasticDrive& e = drive_.at(j);
  return e.k > 0.0 ? e.angle : lastRead_[static_cast<Eigen::Index>(j)];
}

/// Hands every command frame due by now to its joint, wherever it is in the queue (each frame has its own
/// latency; one joint's frames are due in send order), and keeps the rest in order. The queue is compacted
/// in place: it allocates only while it first grows.
void Cosim::deliverCommands() {
  std::size_t kept = 0;
  for (std::size_t i = 0; i < inFlight_.size(); ++i) {
    const InFlight& f = inFlight_[i];
    if (f.deliverTick <= tick_) {
      dmc_fw_receive(&fw_[f.joint], &cfg_[f.joint], f.bytes.data(), f.bytes.size());
    } else {
      if (kept != i) inFlight_[kept] = f;
      ++kept;
    }
  }
  inFlight_.resize(kept);
}

long Cosim::framesRejected() const {
  long r = 0;
  for (const auto& s : fw_)
    r += s.rx.bad_length + s.rx.bad_header + s.rx.bad_crc + s.rx.wrong_joint + s.rx.stale + s.rx.out_of_range;
  return r;
}

}  // namespace dmc::sim
