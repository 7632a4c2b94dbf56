// The online system of Fukazawa et al. (Fig. 2) at the whole-body rate (500 Hz): from a plan sample and the
// measured state, joint commands for current-based torque control.
//
//   1. state estimation: joint angles/velocities/torques from the joint frames, root attitude from the IMU
//      (tilt; yaw from the plan), root position anchored so that the planned contacts sit where planned,
//      joint and root accelerations by filtered differentiation (root linear: from the IMU);
//   2. contact-wrench estimation at the planned unsensed contacts (ContactWrenchEstimator, eqs. 9-12);
//   3. measured ZMP from sensed + estimated wrenches (eq. 1) at the paper's height rule; optionally the
//      contact detection (ContactDetectionConfig): which contacts carry load, whatever the plan says; the
//      contact odometry (ContactOdometry): the root in a frame anchored where the contacts touched down;
//   4. LIPM stabilizer: modified ZMP from CoM, CoM-velocity and ZMP errors;
//   5. distribution of the planned wrenches over every planned contact to realize it (eqs. 2-5);
//   6. torques tau = ID(q_ref, v_ref, a_ref) - J(q_ref)^T w_com (eq. 6), sent with q_ref, v_ref and the
//      small P/D gains of eq. 7 (which runs in the joint firmware).
//
// step() runs these stages in this order, one private member function each (estimateState,
// estimateContacts, measureZmp, stabilize, distribute, computeTorques), each documented with what it reads
// and writes. Orderings: contacts follow model.contacts, sensors model.forceSensors, joints model.actuated.
// No heap allocation in step().
#pragma once

#include "attitude_estimator.hpp"
#include "center_of_mass.hpp"
#include "contact_odometry.hpp"
#include "contact_wrench_estimator.hpp"
#include "forward_kinematics.hpp"
#include "lipm_stabilizer.hpp"
#include "rnea.hpp"
#include "support_polygon.hpp"
#include "wrench_distribution.hpp"
#include "zmp.hpp"

#include <algorithm>
#include <chrono>
#include <memory>
#include <vector>

namespace dmc {

/// One contact of the plan at one instant.
struct PlanContact {
  bool inContact = false;
  Vec6 wrench = Vec6::Zero();  ///< planned wrench, contact frame [f; n]
  double fzMax = 5000.0;       ///< a breaking contact's falling limit, N
};

struct PlanSample {
  VecX q, v, a;                       ///< reference configuration (nq), velocity and acceleration (nv)
  VecX tau;                           ///< planned joint torques (actuated order), added to eq. 6's; empty: none
  std::vector<PlanContact> contacts;  ///< model.contacts order
};

struct Measurement {
  VecX q, dq, tau;                  ///< actuated joints: angle (rad), rate (rad/s), torque Kt r i (N m)
  std::vector<Vec6> forceSensors;   ///< model.forceSensors order, sensor frame
  Vec3 accel = Vec3(0, 0, 9.80665); ///< the first IMU's specific force (IMU frame)
  Vec3 gyro = Vec3::Zero();         ///< rad/s (IMU frame)
};

/// A joint command in SI and the firmware's gain units (A/rad, A/(rad/s)).
struct JointCommand {
  double qRef = 0, dqRef = 0, tauRef = 0, kp = 0, kd = 0;
};

/// Contact detection (beyond the paper): which contacts carry load, decided from the measurements whatever the
/// plan says. The estimator then treats every unsensed contact as free to carry load (the QP's f_z >= 0
/// leaves the unloaded ones at about zero); a contact is detected when its normal force (sensed, or
/// estimated) stays above onForce for onSamples whole-body periods, and released when it stays below
/// offForce for offSamples. The measured ZMP counts an unsensed contact's estimate when the plan or the
/// detection has it in contact, and the stabilizer's support region is the detected contacts'. The
/// distribution keeps the plan's contacts (what the motion was planned to load). Off: the plan decides (the
/// paper). An unsensed contact that the plan has open and that the kinematics hold more than maxGap above
/// where it last touched down (ContactOdometry's anchor, judged by the other contacts' anchors) is not
/// detected, whatever its estimate: the estimator's dynamic residual lands on the free contacts, and a lifted
/// thigh cannot carry load. A planned contact is never gated, so one that lands on a higher surface is
/// detected (and re-anchored) once the plan closes it.
struct ContactDetectionConfig {
  bool enabled = false;
  double onForce = 40.0;   ///< N
  double offForce = 15.0;  ///< N, below onForce (hysteresis)
  int onSamples = 3;       ///< whole-body periods (6 ms at 500 Hz)
  int offSamples = 5;
  double maxGap = 0.01;    ///< m, an unsensed contact's height above its last touchdown; 0: no gating

  /// Throws ConfigError naming the first bad field, its rule, unit and value.
  void check() const {
    config_check::Fields("ContactDetectionConfig")
        .positive({{"onForce", onForce, "N"}, {"onSamples", static_cast<double>(onSamples), "periods"},
                   {"offSamples", static_cast<double>(offSamples), "periods"}})
        .nonNegative({{"offForce", offForce, "N"}, {"maxGap", maxGap, "m"}});
    if (!(offForce < onForce)) config_check::fail("ContactDetectionConfig.offForce", "below onForce", "N", offForce);
  }
};

/// The model-error estimate (issue 16): the steady offset of the estimated CoM from its reference. Encoder
/// offsets, a tilted IMU and mass errors leave the robot's own CoM estimate millimetres off the plan at
/// rest even when the body is where the plan put it, and a robot planted on its contacts cannot move its
/// CoM to cancel a belief: the stabilizer's CoM term would hold the modified ZMP (1 + k1 + k3) times that
/// error away from the measured one for good. The estimate is the CoM error low-passed with time constant
/// 1/rate (horizontal, each component bounded by +-max); the stabilizer runs on the reference CoM and ZMP
/// shifted by it, so it corrects what changes faster than 1/rate and accepts the steady rest. 0: off.
struct ComOffsetConfig {
  /// 1/s; 0: off. 0.5: a 2 s time constant, ten times a push's 0.2 s, so a push is still corrected as a
  /// push (chosen on the robustness suite's A draws and checked on C: README, robustness).
  double rate = 0.5;
  double max = 0.02;  ///< m, each horizontal component's bound

  /// Throws ConfigError naming the first bad field, its rule, unit and value.
  void check() const {
    config_check::Fields("ComOffsetConfig").nonNegative({{"rate", rate, "1/s"}, {"max", max, "m"}});
  }
};

struct OnlineSystemConfig {
  double dt = 0.002;            ///< s, the whole-body period; the one owner (stabilizer.dt is set from it)
  LipmStabilizerConfig stabilizer;  ///< its dt is ignored: OnlineSystem sets it to dt
  DistributionConfig distribution;
  ContactWrenchEstimatorConfig estimator;
  bool stabilize = true;        ///< false: the planned ZMP goes to the distributor unmodified
  bool usePlanAsPrior = true;   ///< estimator regularization towards the planned wrench (see estimator)
  ContactDetectionConfig detection;
  ComOffsetConfig comOffset;
  double friction = 0.5;        ///< the distribution's friction pyramid, dimensionless
  double estimationFriction = 0.8;  ///< the estimator's (what the environment can at most do), dimensionless
  double estimationFzMax = 5000.0;  ///< N
  /// W_k of the distribution, per component [f; n] (per N^2, per (N m)^2).
  Vec6 distributionWeight = (Vec6() << 1, 1, 1, 100, 100, 100).finished();
  double fzMin = 5.0;           ///< N, a contact in the plan keeps at least this much
  double accelCutoffHz = 15.0;  ///< Hz, low-pass of the differentiated joint and root rates
  /// First-order stages of that low-pass on the differentiated gyro (the root's angular acceleration), 1
  /// or 2. Why 2: a difference quotient's white noise grows with frequency, so behind one stage its
  /// variance is still dominated by the band above the cutoff; a second stage removes most of it. The
  /// gyro's is the largest noise in the estimated thigh wrenches and so in the measured ZMP (session 18,
  /// sitting_push.yaml: without gyro noise the ZMP error's high-frequency part halves).
  /// 1 with gyroDerivativeCutoffHz = accelCutoffHz: the session-17 path.
  int gyroDerivativeStages = 2;
  /// Hz, each of those stages' cutoff. Two equal first-order stages at f_c put the cascade's -3 dB point
  /// at 0.644 f_c and delay it by 1/(2 pi f_c) per stage, so at the joints' cutoff (accelCutoffHz, 15 Hz;
  /// session 18) the root's angular acceleration lagged the joints' by a whole stage (10.6 ms) and C's
  /// landing estimate got worse. 23.3 Hz puts the cascade's -3 dB point at 15 Hz: 13.7 ms against the
  /// joints' 10.6 ms, and still 2.3 times less gyro noise than one stage (session 19, measured on A and C:
  /// README, "The gyro's derivative").
  double gyroDerivativeCutoffHz = 23.3;
  double attitudeGain = 1.0;    ///< 1/s
  double minZmpForce = 20.0;    ///< N: below it there is no measured ZMP
  /// The ZMP plane's height: the mean height of these contacts (model.contacts indices) while the plan has
  /// them in contact. Empty: the paper's rule, the planned unsensed contacts (both thighs: their midpoint;
  /// one: that one), else the sensed ones (zmpPlaneHeight).
  std::vector<int> zmpHeightContacts;
  std::vector<double> kp, kd;   ///< per actuated joint (A/rad, A/(rad/s)); empty: zero

  /// Throws ConfigError naming the first bad field, its rule, unit and value (the nested configs' too,
  /// except stabilizer.dt, which OnlineSystem replaces by dt). The fields that depend on the model (kp, kd,
  /// zmpHeightContacts) are checked by OnlineSystem's constructor.
  void check() const {
    const config_check::Fields f("OnlineSystemConfig");
    f.positive({{"dt", dt, "s"}});
    withOneDt().stabilizer.check();
    distribution.check();
    estimator.check();
    detection.check();
    comOffset.check();
    f.nonNegative({{"friction", friction, ""}, {"estimationFriction", estimationFriction, ""},
                   {"estimationFzMax", estimationFzMax, "N"}, {"fzMin", fzMin, "N"}, {"attitudeGain", attitudeGain, "1/s"}})
        .positiveEach("distributionWeight", distributionWeight, "per N^2 / per (N m)^2")
        .positive({{"accelCutoffHz", accelCutoffHz, "Hz"}, {"gyroDerivativeCutoffHz", gyroDerivativeCutoffHz, "Hz"},
                   {"minZmpForce", minZmpForce, "N"}});
    if (gyroDerivativeStages != 1 && gyroDerivativeStages != 2)
      config_check::fail("OnlineSystemConfig.gyroDerivativeStages", "1 or 2", "", gyroDerivativeStages);
  }
  /// This config with stabilizer.dt = dt (the stabilizer runs at the whole-body period).
  OnlineSystemConfig withOneDt() const {
    OnlineSystemConfig c = *this;
    c.stabilizer.dt = dt;
    return c;
  }
};

/// Everything an engineer wants to plot, updated by every step().
struct OnlineSystemLog {
  Vec3 zmpRef = Vec3::Zero(), zmpMeas = Vec3::Zero(), zmpModified = Vec3::Zero();
  Vec3 comOffset = Vec3::Zero();  ///< the model-error estimate (ComOffsetConfig; x, y; z 0)
  bool zmpValid = false;
  /// The plan's contacts carry at least minZmpForce, so zmpRef is theirs; false: zmpRef holds the last valid
  /// one's x, y (before any, the reference CoM's) on this step's plane.
  bool zmpRefValid = false;
  Vec3 com = Vec3::Zero(), comRef = Vec3::Zero(), comVel = Vec3::Zero();
  std::vector<Vec6> measured;     ///< per contact: sensed (from its sensor) or estimated, contact frame
  std::vector<Vec6> distributed;  ///< per contact: w_com (zero when not in the plan)
  DistributionStatus distribution = DistributionStatus::Optimal;
  QpStatus estimation = QpStatus::Optimal;
  int distributionIterations = 0, estimationIterations = 0;
  /// Non-finite samples of this step's measurement (a corrupt frame, a dead sensor), none of which reaches
  /// the state: joint entries (q, dq, tau) held at their last good value; an IMU sample skipped (attitude
  /// and root rates kept); force sensors that make the estimation refuse the step (it keeps its last
  /// wrenches) and leave no measured ZMP.
  int heldJointSamples = 0;
  bool imuSkipped = false;
  int nonFiniteForceSensors = 0;
  /// This step's plan sample was refused (a non-finite value, an f_max negative or not finite): the step
  /// ran on the last accepted one (OnlineSystem::step). planRefusals counts them since construction.
  bool planRefused = false;
  long long planRefusals = 0;
  /// Per contact: carries load by the contact detection (ContactDetectionConfig; without it: the plan's).
  std::vector<int> detected;
  double tEstimate = 0, tEstimation = 0, tStabilizer = 0, tDistribution = 0, tTorque = 0, tTotal = 0;  ///< s
  VecX qEstimate;                 ///< the estimated configuration (nq)
  /// The root position by contact odometry (m; the plan's world at reset(); see ContactOdometry).
  Vec3 rootOdometry = Vec3::Zero();
};

class OnlineSystem {
 public:
  /// The most contacts a model may have: the support region holds every contact's rectangle at once
  /// (fixed capacity, no heap in step()); a model with more is refused at construction.
  static constexpr int kMaxContacts = 32;

  /// Throws ConfigError for a bad config (c.check(), and kp, kd, zmpHeightContacts against the model) and
  /// DescriptionError for a robot without an IMU, with its IMU off the root link, or with more than
  /// kMaxContacts contacts.
  OnlineSystem(const Model& m, const OnlineSystemConfig& c)
      : m_(m), c_(checked(m, c).withOneDt()), d_(m), dref_(m), stab_(c_.stabilizer), att_(c.attitudeGain),
        dist_(static_cast<int>(m.contacts.size()), c.distribution),
        est_(m, estimatedContacts(m, c), sensorFrames(m), c.estimator), odom_(m.contacts.size()) {
    const int na = m.numActuated();
    const std::size_t nc = m.contacts.size();
    for (std::size_t k = 0; k < nc; ++k)
      if (!m.contacts[k].sensed()) unsensed_.push_back(static_cast<int>(k));
    cmd_.resize(m.actuated.size());
    log_.measured.assign(nc, Vec6::Zero());
    log_.distributed.assign(nc, Vec6::Zero());
    log_.detected.assign(nc, 0);
    detectCount_.assign(nc, 0);
    dc_.resize(nc);
    dcOut_.resize(nc);
    dcIndex_.resize(nc);
    estOut_.assign(unsensed_.size(), Vec6::Zero());
    estActive_ = std::make_unique<bool[]>(unsensed_.size() + 1);
    fext_.resize(nc);
    q_ = VecX::Zero(m.nq);
    v_ = VecX::Zero(m.nv);
    qdd_ = VecX::Zero(m.nv);
    tau_ = VecX::Zero(m.nv);
    dqPrev_ = VecX::Zero(na);
    dqAge_.assign(static_cast<std::size_t>(na), 0);
    log_.qEstimate = VecX::Zero(m.nq);
    VecX q0 = VecX::Zero(m.nq);
    if (m.hasFreeFlyer()) q0[6] = 1.0;  // the identity quaternion (x, y, z, w)
    holdAtRest(q0);
  }

  /// Starts from a known configuration (the plan's first sample; size nq and finite, else
  /// std::invalid_argument: a NaN here would be the posture every refused sample falls back to).
  void reset(const VecX& q0) {
    DMC_CHECK_ARGUMENT_SIZE(q0.size(), m_.nq, "OnlineSystem::reset: q0");
    if (!q0.allFinite()) throw std::invalid_argument("OnlineSystem::reset: q0 is not finite");
    q_ = q0;
    holdAtRest(q0);
    att_.reset(Quat(q0[6], q0[3], q0[4], q0[5]).normalized().toRotationMatrix());
    qdd_.setZero();
    wdotStage_.setZero();
    std::fill(dqAge_.begin(), dqAge_.end(), 0);
    wAge_ = 0;
    stab_.reset();
    comPrevValid_ = false;
    detectionStarted_ = false;
    odom_.reset();
    comOffset_.setZero();
    zmpRefHeldValid_ = false;
  }
  /// Starts from the plan's first sample: reset(first.q), and until step() accepts a sample, a refused one
  /// is replaced by `first` at rest (its contacts, wrenches and torques; v = a = 0) rather than by q0 with
  /// no contact, so that a robot that starts on its supports keeps them. Sizes and a finite q are checked
  /// (std::invalid_argument); a `first` step() would refuse otherwise (a NaN rate, wrench or torque, a bad
  /// f_max) is not held: first.q at rest, no contact.
  void reset(const PlanSample& first) {
    DMC_CHECK_ARGUMENT_SIZE(first.q.size(), m_.nq, "OnlineSystem::reset: first.q");
    DMC_CHECK_ARGUMENT_SIZE(first.contacts.size(), m_.contacts.size(), "OnlineSystem::reset: first.contacts");
    if (first.tau.size() != 0) DMC_CHECK_ARGUMENT_SIZE(first.tau.size(), m_.numActuated(), "OnlineSystem::reset: first.tau");
    reset(first.q);
    if (!acceptable(first)) return;
    held_.contacts = first.contacts;
    if (first.tau.size()) held_.tau = first.tau;
  }

  const OnlineSystemLog& log() const { return log_; }
  /// The configuration estimated at the last step (joints from the measurement, the root from the IMU
  /// and the planted contacts; see estimateRoot).
  const VecX& estimatedConfiguration() const { return q_; }
  /// The accelerations estimated at the last step (nv): the filtered derivatives of the joint rates and of
  /// the gyro, the root's linear one from the IMU (what the contact-wrench estimation's eq. 9 uses).
  const VecX& estimatedAcceleration() const { return qdd_; }
  /// The root position by contact odometry at the last step (m): estimatedConfiguration()'s, moved so that
  /// the contacts sit where they touched down rather than where the plan put them. What a task-level
  /// feedback should measure the distance travelled with (sim/cycle_feedback.hpp).
  Vec3 odometryRootPosition() const { return q_.head<3>() + odom_.offset(); }
  const ContactOdometry& odometry() const { return odom_; }
  ContactWrenchEstimator& estimator() { return est_; }
  const OnlineSystemConfig& config() const { return c_; }

 private:
  /// The sample a refused plan sample is replaced by until one is accepted: q0 at rest, no contact (the
  /// plan's first sample's contacts after reset(const PlanSample&)).
  void holdAtRest(const VecX& q0) {
    held_.q = q0;
    held_.v = VecX::Zero(m_.nv);
    held_.a = VecX::Zero(m_.nv);
    held_.tau = VecX::Zero(m_.numActuated());
    held_.contacts.assign(m_.contacts.size(), PlanContact{});
  }

 public:
  /// One whole-body period. Returns the joint commands (actuated order).
  /// The plan's q, v, a, contacts (and tau if not empty) must have the model's sizes; the measurement's
  /// vectors the actuated count and model.forceSensors.size() (checked: a wrong size throws
  /// std::invalid_argument unless DMC_NO_ARGUMENT_CHECKS is defined; a NaN measurement keeps the filters'
  /// last values where it would poison them; the log counts them). A plan sample with a non-finite value
  /// or an f_max that is negative or not finite is refused: the step runs on the last accepted sample
  /// (before any, reset(first)'s first sample at rest with its supports, or reset(q0)'s q0 at rest with no
  /// contact) and log().planRefused says so.
  const std::vector<JointCommand>& step(const PlanSample& sample, const Measurement& meas) {
    checkSizes(sample, meas);
    using clock = std::chrono::steady_clock;
    const auto t0 = clock::now();
    const PlanSample& plan = acceptedPlan(sample);
    referenceKinematics(plan);
    estimateState(plan, meas);
    const auto t1 = clock::now();
    estimateContacts(plan, meas);
    const auto t2 = clock::now();
    measureZmp(plan, meas);
    stabilize(plan);
    const auto t3 = clock::now();
    distribute(plan);
    const auto t4 = clock::now();
    computeTorques(plan);
    const auto t5 = clock::now();
    auto sec = [](auto a, auto b) { return std::chrono::duration<double>(b - a).count(); };
    log_.tEstimate = sec(t0, t1);
    log_.tEstimation = sec(t1, t2);
    log_.tStabilizer = sec(t2, t3);
    log_.tDistribution = sec(t3, t4);
    log_.tTorque = sec(t4, t5);
    log_.tTotal = sec(t0, t5);
    log_.qEstimate = q_;
    return cmd_;
  }

 private:
  static const OnlineSystemConfig& checked(const Model& m, const OnlineSystemConfig& c) {
    c.check();
    const std::size_t na = m.actuated.size();
    if (!c.kp.empty() && c.kp.size() != na)
      throw ConfigError("OnlineSystemConfig.kp: must have one gain per actuated joint (" + std::to_string(na) +
                        "), got " + std::to_string(c.kp.size()));
    if (!c.kd.empty() && c.kd.size() != na)
      throw ConfigError("OnlineSystemConfig.kd: must have one gain per actuated joint (" + std::to_string(na) +
                        "), got " + std::to_string(c.kd.size()));
    for (int k : c.zmpHeightContacts)
      if (k < 0 || k >= static_cast<int>(m.contacts.size()))
        throw ConfigError("OnlineSystemConfig.zmpHeightContacts: must be model.contacts indices (0.." +
                          std::to_string(m.contacts.size()) + "), got " + std::to_string(k));
    if (m.imus.empty()) throw DescriptionError("OnlineSystem: the robot '" + m.name + "' has no IMU");
    if (m.contacts.size() > static_cast<std::size_t>(kMaxContacts))
      throw DescriptionError("OnlineSystem: the robot '" + m.name + "' has " + std::to_string(m.contacts.size()) +
                             " contacts; the support region holds at most " + std::to_string(kMaxContacts) +
                             " (OnlineSystem::kMaxContacts)");
    // estimateRoot takes the IMU's placement in its body as its placement in the root: on any other body the
    // joints between them would tilt the root estimate silently.
    const Index imuBody = m.frames[m.imus[0].frame].body;
    if (m.hasFreeFlyer() && imuBody != 0)
      throw DescriptionError("OnlineSystem: the robot '" + m.name + "': IMU '" + m.imus[0].name + "' is on link '" +
                             m.bodyNames[imuBody] + "', not on the root link '" + m.bodyNames[0] +
                             "' (the root attitude is estimated from it)");
    return c;
  }

  static std::vector<EstimatedContact> estimatedContacts(const Model& m, const OnlineSystemConfig& cfg) {
    std::vector<EstimatedContact> e;
    for (const auto& c : m.contacts)
      if (!c.sensed()) e.push_back({c.frame, c.size_x, c.size_y, cfg.estimationFriction, cfg.estimationFzMax});
    return e;
  }
  static std::vector<Index> sensorFrames(const Model& m) {
    std::vector<Index> f;
    for (const auto& s : m.forceSensors) f.push_back(s.frame);
    return f;
  }

  /// The plan sample this step runs on: `sample` when every value is finite and every f_max >= 0 (it is
  /// kept: the same sizes, so no allocation), else the last one kept (log_.planRefused, planRefusals). A
  /// NaN would reach the inverse dynamics and every joint's torque; a negative f_max the distribution.
  static bool acceptable(const PlanSample& sample) {
    bool ok = sample.q.allFinite() && sample.v.allFinite() && sample.a.allFinite() && sample.tau.allFinite();
    for (const PlanContact& pc : sample.contacts) ok = ok && pc.wrench.allFinite() && std::isfinite(pc.fzMax) && pc.fzMax >= 0;
    return ok;
  }
  const PlanSample& acceptedPlan(const PlanSample& sample) {
    const bool ok = acceptable(sample);
    log_.planRefused = !ok;
    if (!ok) {
      ++log_.planRefusals;
      return held_;
    }
    held_.q = sample.q;
    held_.v = sample.v;
    held_.a = sample.a;
    if (sample.tau.size()) held_.tau = sample.tau;
    else held_.tau.setZero();  // the same torques: none planned adds zero
    held_.contacts = sample.contacts;
    return sample;
  }

  /// Wrong sizes are the caller's bug: std::invalid_argument naming the argument.
  void checkSizes(const PlanSample& p, const Measurement& me) const {
    const int na = m_.numActuated();
    DMC_CHECK_ARGUMENT_SIZE(p.q.size(), m_.nq, "OnlineSystem::step: plan.q");
    DMC_CHECK_ARGUMENT_SIZE(p.v.size(), m_.nv, "OnlineSystem::step: plan.v");
    DMC_CHECK_ARGUMENT_SIZE(p.a.size(), m_.nv, "OnlineSystem::step: plan.a");
    DMC_CHECK_ARGUMENT_SIZE(p.contacts.size(), m_.contacts.size(), "OnlineSystem::step: plan.contacts");
    if (p.tau.size() != 0) DMC_CHECK_ARGUMENT_SIZE(p.tau.size(), na, "OnlineSystem::step: plan.tau");
    DMC_CHECK_ARGUMENT_SIZE(me.q.size(), na, "OnlineSystem::step: measurement.q");
    DMC_CHECK_ARGUMENT_SIZE(me.dq.size(), na, "OnlineSystem::step: measurement.dq");
    DMC_CHECK_ARGUMENT_SIZE(me.tau.size(), na, "OnlineSystem::step: measurement.tau");
    DMC_CHECK_ARGUMENT_SIZE(me.forceSensors.size(), m_.forceSensors.size(), "OnlineSystem::step: measurement.forceSensors");
  }

  /// Reads plan.q; writes dref_'s placements (the planned contacts' placements, used by every stage).
  void referenceKinematics(const PlanSample& plan) {
    forwardKinematics(m_, dref_, plan.q);
    updateFramePlacements(m_, dref_);
  }

  /// Stage 1. Reads the measurement, plan.q (yaw, root position) and dref_; writes the estimated state q_,
  /// v_, qdd_, tau_ (and d_ at an intermediate q_), the filters' memory and the log's counts of non-finite
  /// samples.
  void estimateState(const PlanSample& plan, const Measurement& meas) {
    const double alpha = 1.0 - std::exp(-2.0 * M_PI * c_.accelCutoffHz * c_.dt);
    log_.heldJointSamples = 0;
    log_.imuSkipped = false;
    estimateJoints(meas, alpha);
    if (m_.hasFreeFlyer()) estimateRoot(plan, meas, alpha);
    log_.nonFiniteForceSensors = 0;
    for (const Vec6& r : meas.forceSensors) log_.nonFiniteForceSensors += r.allFinite() ? 0 : 1;
  }

  /// The derivative of a rate whose previous good sample is `age` periods old (0: none yet, so none).
  /// Non-finite samples in between are held, not sampled: the difference spans the whole gap.
  static double rateDerivative(double now, double prev, int age, double dt) {
    return age > 0 ? (now - prev) / (age * dt) : 0.0;
  }
  /// One more period since a rate's last good sample (none yet stays none; bounded far above any gap).
  static void ageOneStep(int& age) {
    if (age > 0 && age < (1 << 30)) ++age;
  }

  /// Joint angles, rates and torques from the measurement; joint accelerations by filtered differentiation.
  void estimateJoints(const Measurement& meas, double alpha) {
    for (std::size_t j = 0; j < m_.actuated.size(); ++j) {
      const Index b = m_.actuated[j];
      const Eigen::Index jj = static_cast<Eigen::Index>(j);
      // A non-finite sample (a corrupt frame decoded as NaN, a dead sensor) keeps the last good value, so
      // it never reaches the filters' state.
      if (std::isfinite(meas.q[jj])) q_[m_.idxQ[b]] = meas.q[jj];
      else ++log_.heldJointSamples;
      if (std::isfinite(meas.tau[jj])) tau_[m_.idxV[b]] = meas.tau[jj];
      else ++log_.heldJointSamples;
      if (!std::isfinite(meas.dq[jj])) {
        ++log_.heldJointSamples;
        ageOneStep(dqAge_[j]);
        continue;
      }
      v_[m_.idxV[b]] = meas.dq[jj];
      const double acc = rateDerivative(meas.dq[jj], dqPrev_[jj], dqAge_[j], c_.dt);
      qdd_[m_.idxV[b]] += alpha * (acc - qdd_[m_.idxV[b]]);
      dqPrev_[jj] = meas.dq[jj];
      dqAge_[j] = 1;
    }
  }

  /// The free flyer: attitude from the IMU (tilt; yaw from the plan), position anchored so that the
  /// planned contacts sit where planned, rates and accelerations from the IMU.
  void estimateRoot(const PlanSample& plan, const Measurement& meas, double alpha) {
    const double dt = c_.dt;
    const Frame& imu = m_.frames[m_.imus[0].frame];
    const Mat3 Rimu = imu.placement.R;  // IMU in its body; the IMU sits on the root here
    att_.update(meas.gyro, meas.accel, Rimu, dt);
    const Mat3 Rref = Quat(plan.q[6], plan.q[3], plan.q[4], plan.q[5]).normalized().toRotationMatrix();
    const Mat3 R = AttitudeEstimator::withYawOf(att_.rotation(), Rref);
    const Quat Q(R);
    q_.segment<4>(3) = Q.coeffs();
    // Root position: the planned contacts where the plan puts them (mean offset over those in contact).
    q_.head<3>() = plan.q.head<3>();
    forwardKinematics(m_, d_, q_);
    updateFramePlacements(m_, d_);
    Vec3 shift = Vec3::Zero();
    int n = 0;
    for (std::size_t k = 0; k < m_.contacts.size(); ++k)
      if (plan.contacts[k].inContact) {
        shift += dref_.oMf[m_.contacts[k].frame].p - d_.oMf[m_.contacts[k].frame].p;
        ++n;
      }
    if (n) q_.head<3>() += shift / n;
    // Root rates: angular from the gyro (root frame), its derivative filtered; linear acceleration from the
    // IMU's specific force (the root's own velocity is not needed: eq. 9 has no velocity term).
    if (!meas.gyro.allFinite() || !meas.accel.allFinite()) {
      log_.imuSkipped = true;
      ageOneStep(wAge_);
      return;
    }
    const Vec3 w = Rimu * meas.gyro;
    Vec3 wdot;
    for (int i = 0; i < 3; ++i) wdot[i] = rateDerivative(w[i], wPrev_[i], wAge_, dt);
    wPrev_ = w;
    wAge_ = 1;
    v_.segment<3>(3) = w;
    v_.head<3>().setZero();
    const double beta = 1.0 - std::exp(-2.0 * M_PI * c_.gyroDerivativeCutoffHz * dt);
    wdotStage_ += beta * (wdot - wdotStage_);  // the first stage (used when there are two)
    qdd_.segment<3>(3) += beta * ((c_.gyroDerivativeStages == 2 ? wdotStage_ : wdot) - qdd_.segment<3>(3));
    // Acceleration of the root origin: the IMU point's minus the rigid-body terms to the origin (root axes).
    const Vec3 r = imu.placement.p;
    const Vec3 aImu = Rimu * meas.accel + R.transpose() * m_.gravity;
    const Vec3 aRoot = aImu - qdd_.segment<3>(3).cross(r) - w.cross(w.cross(r));
    qdd_.head<3>() += alpha * (aRoot - qdd_.head<3>());
  }

  /// Stage 2. Reads the estimated state, the force sensors and the plan's contacts (which unsensed ones
  /// to estimate, their planned wrenches as priors); writes estOut_ (per unsensed contact, contact frame)
  /// and the log's estimation status.
  void estimateContacts(const PlanSample& plan, const Measurement& meas) {
    for (std::size_t i = 0; i < unsensed_.size(); ++i) {
      // With contact detection every unsensed contact may carry load: the residuals decide.
      estActive_[i] = plan.contacts[unsensed_[i]].inContact || c_.detection.enabled;
      if (c_.usePlanAsPrior) est_.setPrior(static_cast<int>(i), plan.contacts[unsensed_[i]].wrench);
    }
    log_.estimation = est_.estimate(q_, v_, qdd_, tau_, meas.forceSensors.data(), estActive_.get(), estOut_.data());
    log_.estimationIterations = est_.iterations();
  }

  /// Stage 3. Reads q_ (contact placements: d_ is recomputed at it), the sensed and estimated wrenches, the
  /// plan's contacts and dref_; writes log_.measured, the contact states (detectContacts), the odometry (from
  /// the contact states) and log_.rootOdometry, the reference ZMP
  /// log_.zmpRef and the measured one log_.zmpMeas / zmpValid, on the plane zmpPlaneHeight gives (the
  /// paper's rule) at the planned contacts. An unsensed contact counts when the plan or the detection has it
  /// in contact.
  void measureZmp(const PlanSample& plan, const Measurement& meas) {
    forwardKinematics(m_, d_, q_);
    updateFramePlacements(m_, d_);
    for (std::size_t k = 0; k < m_.contacts.size(); ++k) {
      const ContactSurface& cs = m_.contacts[k];
      log_.measured[k] = cs.sensed() ? sensedWrench(cs, d_.oMf[cs.frame], meas) : estimatedWrench(static_cast<int>(k));
    }
    detectContacts(plan);
    odom_.update(estimatedContactPosition(), [&](std::size_t k) { return log_.detected[k] != 0; });
    log_.rootOdometry = odometryRootPosition();
    ZmpAccumulator measured, reference;
    for (std::size_t k = 0; k < m_.contacts.size(); ++k) {
      const ContactSurface& cs = m_.contacts[k];
      if (!cs.sensed() && !plan.contacts[k].inContact && !log_.detected[k]) log_.measured[k].setZero();
      const SE3& X = d_.oMf[cs.frame];
      const Vec6& w = log_.measured[k];
      measured.add(X.p, X.R * w.head<3>(), X.R * w.tail<3>());
      const SE3& Xr = dref_.oMf[cs.frame];
      if (plan.contacts[k].inContact)
        reference.add(Xr.p, Xr.R * plan.contacts[k].wrench.head<3>(), Xr.R * plan.contacts[k].wrench.tail<3>());
    }
    const double h = zmpPlaneHeight(m_, dref_, [&](std::size_t k) { return plan.contacts[k].inContact; },
                                    c_.zmpHeightContacts);
    log_.zmpRef = referenceZmp(reference, h, plan);
    log_.zmpValid = measured.zmp(h, c_.minZmpForce, log_.zmpMeas);
  }

  /// The plan's ZMP on the plane z = h; when its contacts carry less than minZmpForce (no reference ZMP),
  /// the last valid one's x, y (before any: the reference CoM's), so the stabilizer's target never jumps
  /// to the world origin. log_.zmpRefValid says which. Reads plan.q (dref_'s CoM in that case only).
  Vec3 referenceZmp(const ZmpAccumulator& reference, double h, const PlanSample& plan) {
    Vec3 z(0, 0, h);
    log_.zmpRefValid = reference.zmp(h, c_.minZmpForce, z);
    if (log_.zmpRefValid) {
      zmpRefHeld_ = z.head<2>();
      zmpRefHeldValid_ = true;
      return z;
    }
    if (!zmpRefHeldValid_) zmpRefHeld_ = centerOfMass(m_, dref_, plan.q).head<2>();
    return Vec3(zmpRefHeld_.x(), zmpRefHeld_.y(), h);
  }

  /// Stage 3a. Reads each contact's normal force in log_.measured, its height above its last touchdown
  /// (liftedClear) and the plan's contacts; writes
  /// log_.detected and the detectors' counters. Without detection (and at the first step) the plan's states.
  void detectContacts(const PlanSample& plan) {
    const ContactDetectionConfig& dc = c_.detection;
    for (std::size_t k = 0; k < m_.contacts.size(); ++k) {
      if (!dc.enabled || !detectionStarted_) {
        log_.detected[k] = plan.contacts[k].inContact ? 1 : 0;
        detectCount_[k] = 0;
        continue;
      }
      const double fz = liftedClear(k, plan) ? 0.0 : log_.measured[k][2];
      const bool on = log_.detected[k] != 0;
      // The consecutive samples that argue for a change (a NaN force argues for none).
      const bool change = on ? fz < dc.offForce : fz > dc.onForce;
      detectCount_[k] = change ? detectCount_[k] + 1 : 0;
      if (detectCount_[k] >= (on ? dc.offSamples : dc.onSamples)) {
        log_.detected[k] = on ? 0 : 1;
        detectCount_[k] = 0;
      }
    }
    detectionStarted_ = true;
  }

  /// Unsensed contact k, open in the plan, stands more than detection.maxGap above where it last touched
  /// down: its odometry anchor against its position at the current estimate (d_), placed by the other
  /// contacts' anchors.
  bool liftedClear(std::size_t k, const PlanSample& plan) const {
    const double gap = c_.detection.maxGap;
    if (gap <= 0.0 || m_.contacts[k].sensed() || plan.contacts[k].inContact || !odom_.touched(k)) return false;
    const auto position = estimatedContactPosition();
    return position(k).z() + odom_.offsetWithout(k, position).z() - odom_.anchor(k).z() > gap;
  }
  /// Contact k's position (world) in the placements of a Data: what the odometry is fed.
  struct ContactPosition {
    const Model& m;
    const Data& d;
    const Vec3& operator()(std::size_t k) const { return d.oMf[m.contacts[k].frame].p; }
  };
  /// At the estimate d_ holds.
  ContactPosition estimatedContactPosition() const { return {m_, d_}; }

  /// The reading of contact cs's sensor moved to the contact frame X (same body), [f; n].
  Vec6 sensedWrench(const ContactSurface& cs, const SE3& X, const Measurement& meas) const {
    const SE3& S = d_.oMf[m_.forceSensors[cs.sensor].frame];
    const Vec6& r = meas.forceSensors[cs.sensor];
    const Vec3 fw = S.R * r.head<3>(), nw = S.R * r.tail<3>() + (S.p - X.p).cross(fw);
    Vec6 w;
    w << X.R.transpose() * fw, X.R.transpose() * nw;
    return w;
  }
  /// The estimator's wrench at unsensed contact k.
  Vec6 estimatedWrench(int k) const {
    Vec6 w = Vec6::Zero();
    for (std::size_t i = 0; i < unsensed_.size(); ++i)
      if (unsensed_[i] == k) w = estOut_[i];
    return w;
  }

  /// Stage 4. Reads q_ (CoM), the plan (reference CoM and its velocity, support region) and the ZMPs of
  /// stage 3; writes the CoM memory, the stabilizer's state and log_.zmpModified (the distribution's
  /// target), com, comRef, comVel, and the model-error estimate (updateComOffset).
  void stabilize(const PlanSample& plan) {
    const Vec3 com = centerOfMass(m_, d_, q_);
    if (!comPrevValid_) comPrev_ = com;
    const Vec3 comVel = (com - comPrev_) / c_.dt;
    comPrev_ = com;
    comPrevValid_ = true;
    centerOfMass(m_, dref_, plan.q, plan.v);
    const Vec3 comRef = dref_.com, comVelRef = dref_.vcom;
    // The support region: the detected contacts (the plan's without detection, or when none is detected).
    auto addSupport = [&](auto inSupport) {
      for (std::size_t k = 0; k < m_.contacts.size(); ++k)
        if (inSupport(k)) support_.addRectangle(dref_.oMf[m_.contacts[k].frame], m_.contacts[k].size_x, m_.contacts[k].size_y);
    };
    support_.clear();
    addSupport([&](std::size_t k) { return log_.detected[k] != 0; });
    if (support_.empty()) addSupport([&](std::size_t k) { return plan.contacts[k].inContact; });
    Vec3 target = log_.zmpRef;
    if (c_.stabilize) {
      updateComOffset(com - comRef);
      const auto& so = stab_.update(comRef + comOffset_, comVelRef, log_.zmpRef + comOffset_, com, comVel,
                                    log_.zmpValid ? &log_.zmpMeas : nullptr, support_);
      target = so.modifiedZmp;
      log_.comVel = so.filteredComVelocity;
    } else {
      log_.comVel = comVel;
    }
    log_.zmpModified = target;
    log_.com = com;
    log_.comRef = comRef;
  }

  /// Stage 5. Reads the plan's contacts (placements from dref_, wrenches, f_max) and log_.zmpModified;
  /// writes dc_, dcIndex_ and dcOut_ (the first nDistributed_ entries: the contacts in the plan) and the
  /// log's distributed wrenches and status.
  void distribute(const PlanSample& plan) {
    int n = 0;
    for (std::size_t k = 0; k < m_.contacts.size(); ++k) {
      if (!plan.contacts[k].inContact) continue;
      DistributionContact& dc = dc_[n];
      dc.placement = dref_.oMf[m_.contacts[k].frame];
      dc.reference = plan.contacts[k].wrench;
      dc.sizeX = m_.contacts[k].size_x;
      dc.sizeY = m_.contacts[k].size_y;
      dc.friction = c_.friction;
      dc.weight = c_.distributionWeight;
      dc.fzMax = m_.contacts[k].limitFz(plan.contacts[k].fzMax);
      dc.fzMin = std::min(c_.fzMin, dc.fzMax);
      dcIndex_[n++] = static_cast<int>(k);
    }
    nDistributed_ = n;
    log_.distribution = dist_.solve(dc_.data(), n, log_.zmpModified, dcOut_.data());
    log_.distributionIterations = dist_.iterations();
    for (auto& w : log_.distributed) w.setZero();
    for (int i = 0; i < n; ++i) log_.distributed[dcIndex_[i]] = dcOut_[i];
  }

  /// Stage 6. Reads the plan (q, v, a, tau) and the distributed wrenches; writes cmd_: tau = ID(q_ref,
  /// v_ref, a_ref) - J^T w_com (eq. 6) plus the planned torques, with q_ref, v_ref and the gains.
  void computeTorques(const PlanSample& plan) {
    const int n = nDistributed_;
    for (int i = 0; i < n; ++i) {
      fext_[i].frame = m_.contacts[dcIndex_[i]].frame;
      fext_[i].wrench = Force(dcOut_[i].head<3>(), dcOut_[i].tail<3>());
      fext_[i].reference = ReferenceFrame::Local;
    }
    const VecX& tau = rnea(m_, dref_, plan.q, plan.v, plan.a, fext_.data(), static_cast<std::size_t>(n));
    for (std::size_t j = 0; j < m_.actuated.size(); ++j) {
      const Index b = m_.actuated[j];
      JointCommand& c = cmd_[j];
      c.qRef = plan.q[m_.idxQ[b]];
      c.dqRef = plan.v[m_.idxV[b]];
      c.tauRef = tau[m_.idxV[b]] + (plan.tau.size() ? plan.tau[static_cast<Eigen::Index>(j)] : 0.0);
      c.kp = c_.kp.empty() ? 0.0 : c_.kp[j];
      c.kd = c_.kd.empty() ? 0.0 : c_.kd[j];
    }
  }

  /// The model-error estimate (ComOffsetConfig) from this step's CoM error (estimated - reference, m):
  /// updates comOffset_ and log_.comOffset.
  void updateComOffset(const Vec3& error) {
    const ComOffsetConfig& o = c_.comOffset;
    if (o.rate > 0.0 && error.head<2>().allFinite()) {  // a non-finite CoM (never expected) leaves it held
      const double a = std::min(1.0, o.rate * c_.dt);
      for (int i = 0; i < 2; ++i) comOffset_[i] = std::min(o.max, std::max(-o.max, comOffset_[i] + a * (error[i] - comOffset_[i])));
    }
    log_.comOffset = comOffset_;
  }

  const Model& m_;
  OnlineSystemConfig c_;
  Data d_, dref_;
  LipmStabilizer stab_;
  AttitudeEstimator att_;
  WrenchDistributor dist_;
  ContactWrenchEstimator est_;
  ContactOdometry odom_;
  SupportPolygon<4 * kMaxContacts> support_;  ///< four corners per contact
  std::vector<int> unsensed_, dcIndex_;
  std::vector<JointCommand> cmd_;
  std::vector<DistributionContact> dc_;
  std::vector<Vec6> dcOut_, estOut_;
  std::unique_ptr<bool[]> estActive_;
  std::vector<FrameWrench> fext_;
  OnlineSystemLog log_;
  PlanSample held_;  ///< the last accepted plan sample (acceptedPlan), sized once
  VecX q_, v_, qdd_, tau_, dqPrev_;
  /// Periods since each joint's last finite dq (dqPrev_), and the gyro's (wPrev_); 0: none since reset().
  std::vector<int> dqAge_;
  int wAge_ = 0;
  std::vector<int> detectCount_;  ///< per contact: consecutive samples arguing for a change of state
  Vec3 wPrev_ = Vec3::Zero(), comPrev_ = Vec3::Zero();
  Vec3 wdotStage_ = Vec3::Zero();  // the gyro derivative's first low-pass stage (gyroDerivativeStages 2)
  Vec3 comOffset_ = Vec3::Zero();  ///< the model-error estimate (ComOffsetConfig)
  int nDistributed_ = 0;  ///< contacts in this step's distribution (stage 5 to 6)
  Eigen::Vector2d zmpRefHeld_ = Eigen::Vector2d::Zero();  ///< the last valid reference ZMP's x, y (referenceZmp)
  bool zmpRefHeldValid_ = false;
  bool comPrevValid_ = false, detectionStarted_ = false;
};

}  // namespace dmc
