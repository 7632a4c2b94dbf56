// How a motion went, from every frame of a run whether or not it writes a log: the figures a run reports
// about its motion (summary.json's "contacts", "estimation", "zmp", "motion" and "force_sensors"), apart
// from the run's outcome (sim/simulation.hpp: duration, fall, faults, distances).
//
// The motion figures are properties of the motion in their own right: how far a loaded hand slid, the
// largest contact force, how often a joint ran into its torque or current limit, how close a joint came
// to its velocity limit, the effort. The planner (tools/planner) weighs them into its fitness; nothing here
// depends on it.
#pragma once

#include "cosim.hpp"

#include <dmc/model.hpp>

#include <cmath>
#include <string>
#include <utility>
#include <vector>

namespace dmc::sim {

class OnlineLayer;

/// One frame instant as the metrics and the log see it, after the whole-body layer's update: what the
/// layer was given and the simulator's truth. `data` holds the forward kinematics (frame placements) of
/// the true configuration `q`, computed once per frame for every reader.
struct Frame {
  double t;
  const std::vector<dmc_fw_state_frame>& joints;  ///< the decoded state frames (actuated order)
  const SensorReadings& seen;                     ///< the sensors as the layer saw them
  const VecX& q;
  const VecX& v;
  const Data& data;
  const std::vector<ContactTruth>& contacts;      ///< the plant's contact truth
  const VecX& appliedTorques;                     ///< N m, the plant's joint torques over the last step
  const OnlineLayer* online;                      ///< the online system's layer, if it is the controller
};

/// A force sensor's largest true wrench, N (impact runs).
struct SensorPeak {
  std::string sensor;
  double fz = 0.0;     ///< largest normal force (sensor z)
  double force = 0.0;  ///< largest force magnitude
};

/// Online runs: the whole-body layer's refusals and fallbacks over the run, every whole-body period counted
/// (summary.json's "online"; OnlineSystemLog says what each one means). Zero in a healthy run: the
/// refusals, held samples, skipped IMU samples, non-finite readings, distribution fallbacks and non-finite
/// commands. The others can be non-zero by design: a moment-relaxed distribution (the ZMP outside what the
/// limits allow), an estimation at its iteration cap, a reference ZMP held while the plan's contacts carry
/// too little.
struct OnlineHealth {
  long periods = 0;                      ///< whole-body periods seen
  long long planRefusals = 0;            ///< plan samples refused (the last accepted one held)
  long zmpRefHeld = 0;                   ///< periods whose reference ZMP was held (the plan's carried too little)
  long long heldJointSamples = 0;        ///< non-finite q, dq or tau entries held at their last good value
  long imuSkipped = 0;                   ///< periods whose IMU sample was not finite
  long long nonFiniteForceSensors = 0;   ///< non-finite force-sensor readings
  long distributionNotOptimal = 0;       ///< periods whose wrench distribution was not Optimal...
  long distributionFallback = 0;         ///< ...of them the clipped-reference fallback or invalid input
  long estimationNotOptimal = 0;         ///< periods whose contact-wrench estimation QP was not Optimal
  long long commandConversionFailures = 0;  ///< non-finite commands replaced before sending (OnlineLayer)

  struct Counter {
    const char* name;  ///< its summary.json name
    long long value;
    bool mustBeZero;   ///< zero in a healthy run
  };
  /// Every counter but `periods`, in summary.json's order (the one list of them).
  std::vector<Counter> counters() const {
    return {{"plan_refusals", planRefusals, true},
            {"zmp_ref_held", zmpRefHeld, false},
            {"held_joint_samples", heldJointSamples, true},
            {"imu_skipped", imuSkipped, true},
            {"non_finite_force_sensors", nonFiniteForceSensors, true},
            {"distribution_not_optimal", distributionNotOptimal, false},
            {"distribution_fallback", distributionFallback, true},
            {"estimation_not_optimal", estimationNotOptimal, false},
            {"command_conversion_failures", commandConversionFailures, true}};
  }
  /// The counters that are zero in a healthy run, with their summary.json names.
  std::vector<std::pair<const char*, long long>> mustBeZero() const {
    std::vector<std::pair<const char*, long long>> out;
    for (const Counter& c : counters())
      if (c.mustBeZero) out.emplace_back(c.name, c.value);
    return out;
  }
};

struct MotionMetrics {
  std::vector<std::pair<std::string, double>> meanFz;  ///< per named contact: mean true normal force, N
  /// Online runs, from MetricsOptions::start on: RMS of estimated - true normal force over the unsensed
  /// planned contacts, N; NaN when there was none.
  double estimationThighFzRms = NAN;
  /// The same over the landings only (MetricsOptions::landingWindow after each planned make of an
  /// unsensed contact); NaN when the run has none.
  double landingThighFzRms = NAN;
  long landingSamples = 0;
  double zmpTrackingRms = NAN;  ///< online runs: RMS of measured - modified ZMP (horizontal), m
  /// m: per sensed contact (the hands), the largest horizontal displacement of its frame from where it
  /// was when it became loaded (true force above MetricsOptions::slipLoadN and, on an online run, planned
  /// in contact), while it stays loaded; the largest over the hands.
  double handSlip = 0.0;
  std::string handSlipContact;
  double peakContactForce = 0.0;  ///< N, the largest true contact force magnitude, any contact
  std::string peakContactForceContact;
  /// Fraction of frames in which some joint's firmware reported its torque or current limit active.
  double torqueLimitedFraction = 0.0;
  double velocityRatioMax = 0.0;  ///< max over frames and joints of |measured dq| / velocity limit
  double effort = 0.0;            ///< mean over frames of the mean over joints of (tau / effort limit)^2
  /// With MetricsOptions::sensorPeaks: per force sensor, its peak at every mechanical step (the 500 Hz
  /// frames would cut the top off a peak a few milliseconds wide); empty otherwise.
  std::vector<SensorPeak> forceSensorPeaks;
  OnlineHealth online;  ///< online runs only (zero otherwise)
};

struct MetricsOptions {
  double slipLoadN = 20.0;     ///< N: a contact carrying more than this is loaded (hand slip)
  double start = 1.0;          ///< s: the estimation and ZMP statistics start here (after the landing)
  double landingWindow = 0.5;  ///< s after a planned make of an unsensed contact that counts as its landing
  bool sensorPeaks = false;    ///< track every force sensor's peak at every mechanical step
};

class Metrics {
 public:
  /// `jointBodies`: the body of each actuated joint (the frames' order); `online`: the controller is the
  /// online system (the estimation and ZMP statistics, and hand loading needs the plan's contact).
  Metrics(const Model& m, const std::vector<Index>& jointBodies, bool online, const MetricsOptions& o);

  void frame(const Frame& f);
  /// After every mechanical step: the true force sensor wrenches (with MetricsOptions::sensorPeaks).
  void mechanicalStep(const std::vector<Vec6>& forceSensorWrenches);
  MotionMetrics values() const;
  const MetricsOptions& options() const { return o_; }

 private:
  void estimationErrors(const Frame& f);
  void onlineHealth(const Frame& f);
  void contactFigures(const Frame& f);
  void jointFigures(const Frame& f);

  const Model& m_;
  const std::vector<Index>& bodies_;
  bool online_;
  MetricsOptions o_;
  std::vector<double> slip_, peak_, fzSum_;
  std::vector<Vec3> anchor_;
  std::vector<bool> loaded_, planned_;
  std::vector<double> madeAt_;  ///< s: the last planned make of each contact
  struct Rms {  ///< root mean square; NaN when it saw nothing
    double sq = 0.0;
    long n = 0;
    void add(double e) { addSquared(e * e); }
    void addSquared(double e2) {
      sq += e2;
      ++n;
    }
    double value() const { return n ? std::sqrt(sq / static_cast<double>(n)) : NAN; }
  };
  Rms estimation_, landing_, zmp_;
  long frames_ = 0, limitedFrames_ = 0;
  double velocityRatioMax_ = 0.0, effortSum_ = 0.0;
  std::vector<double> peakFz_, peakF_;  ///< per force sensor
  OnlineHealth health_;
};

}  // namespace dmc::sim
