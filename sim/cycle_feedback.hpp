// Task-level feedback for a cyclic keyframe motion (issue 16, "tolerate and correct"): before each cycle
// the layer measures how far the robot really moved, from its own sensing, against the plan's pelvis, and
// re-plans the rest of the motion so that this cycle's pelvis shift and hand steps make up `gain` times the
// difference in x and y (world). Only keyframes after the correction instant change, so the plan in force
// so far is not touched: the samples up to the cycle's first keyframe are the old plan's.
//
// The pelvis is measured by contact odometry (dmc::ContactOdometry: joint encoders and IMU, the root placed
// so that the closed contacts sit where they touched down), or, with `odometry` false, by the online
// system's own estimate (the root placed so that the closed contacts sit where the plan put them). The
// latter cannot see a hand that lands off its plan: it anchors the estimate on the plan itself, so the
// feedback chases its own plan (session 11: C's pelvis 3.5 cm ahead of the plan while the estimate said
// 1 cm behind it).
//
// What neither can see: a planted contact that slides (it stays anchored where it touched down), and
// errors that move the body and its kinematics alike (a joint zero offset, an IMU tilt).
#pragma once

#include "keyframes.hpp"

#include <dmc/errors.hpp>
#include "online_layer.hpp"

#include <algorithm>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace dmc::sim {

/// The cycles of a flattened motion: the first keyframe of each (Keyframe::cycle), and when it starts (the
/// keyframe before it: the previous cycle's or the setup's end).
struct MotionCycles {
  std::vector<std::size_t> first;
  std::vector<double> start;
  explicit MotionCycles(const KeyframeMotion& mo) {
    for (std::size_t k = 1; k < mo.keyframes.size(); ++k)
      if (mo.keyframes[k].cycle >= 0 && mo.keyframes[k].cycle != mo.keyframes[k - 1].cycle) {
        first.push_back(k);
        start.push_back(mo.keyframes[k - 1].t);
      }
  }
};

/// The keyframe of cycle `c` from which its pelvis correction applies: the cycle's last keyframe that moves
/// the root (sideways.yaml: the landing). Before it the robot hangs on its planted hands (the lift and the
/// shift), and the pelvis keeps its planned place relative to them; a correction made there moves the centre
/// of mass over the hands' support and rocked the robot by up to 0.14 rad (session 12: 9 of 20 draws above
/// 0.06 rad with the correction from the lift, 3 with it from the landing). A cycle that moves no root: the
/// first later keyframe that does (kf.size() if none), so the pelvis still follows the hands.
inline std::size_t rootCorrectionKeyframe(const KeyframeMotion& mo, const MotionCycles& cycles, std::size_t c) {
  const auto& kf = mo.keyframes;
  const std::size_t end = c + 1 < cycles.first.size() ? cycles.first[c + 1] : kf.size();
  std::size_t kr = kf.size();
  for (std::size_t k = cycles.first.at(c); k < end; ++k)
    if (!(kf[k].root == kf[k - 1].root)) kr = k;
  for (std::size_t k = end; kr == kf.size() && k < kf.size(); ++k)
    if (!(kf[k].root == kf[k - 1].root)) kr = k;
  return kr;
}

/// Moves cycle `c`'s pelvis and its hand steps by d (world, m), and everything after them: the root from
/// rootCorrectionKeyframe on, each placed contact from the first keyframe of the cycle that moves it (so a
/// planted hand stays where it is until it steps).
inline void shiftCycle(KeyframeMotion& mo, const MotionCycles& cycles, std::size_t c, const Vec3& d) {
  auto& kf = mo.keyframes;
  const std::size_t k0 = cycles.first.at(c);
  const std::size_t kr = rootCorrectionKeyframe(mo, cycles, c);
  for (std::size_t k = kr; k < kf.size(); ++k) kf[k].root += d;
  for (const std::string& n : mo.placedContacts) {
    auto at = [&](std::size_t k) -> Vec3* {
      for (auto& [name, v] : kf[k].placed)
        if (name == n) return &v;
      return nullptr;
    };
    std::size_t kh = k0;
    while (kh < kf.size() && at(kh) && at(kh - 1) && *at(kh) == *at(kh - 1)) ++kh;
    for (std::size_t k = kh; k < kf.size(); ++k)
      if (Vec3* v = at(k)) *v += d;
  }
}

class CycleFeedbackLayer : public WholeBodyLayer {
 public:
  /// `plan` is planFromKeyframes(m, motion, q0); `odometry`: measure the pelvis by contact odometry (else by
  /// the estimate anchored on the plan); `window` (s): the pelvis error is averaged over this long before
  /// each cycle starts.
  CycleFeedbackLayer(const Model& m, const ControllerSettings& c, KeyframeMotion motion, VecX q0, PlanTrajectory plan,
                     double gain, bool odometry, double window = 0.2)
      : m_(m), motion_(std::move(motion)), q0_(std::move(q0)), cycles_(motion_), plan_(std::move(plan)),
        online_(m, c, plan_, c.stabilizer), gain_(gain), odometry_(odometry), window_(window) {}

  void update(double t, const std::vector<dmc_fw_state_frame>& joints, const SensorReadings& s,
              std::vector<dmc_fw_command>& cmd) override {
    if (next_ < cycles_.start.size() && t >= cycles_.start[next_]) correct();
    online_.update(t, joints, s, cmd);
    if (next_ < cycles_.start.size() && t >= cycles_.start[next_] - window_) {
      const OnlineSystem& sys = online_.system();
      const Vec3 root = odometry_ ? sys.odometryRootPosition() : Vec3(sys.estimatedConfiguration().head<3>());
      error_ += root - online_.plan().q.head<3>();
      ++samples_;
    }
  }

  static constexpr double kMaxCorrection = 0.1;
  const OnlineLayer& online() const { return online_; }
  /// Corrections not made (too large, or a plan the robot cannot follow).
  int rejected() const { return rejected_; }
  /// The corrections made so far (world, m), one per cycle started.
  const std::vector<Vec3>& corrections() const { return corrections_; }

 private:
  /// A correction beyond kMaxCorrection (m) means the estimate, not the robot, is off: it is not made. A
  /// re-plan the robot cannot follow (ConfigError: a joint out of range, no contact carrying it) keeps the
  /// plan in force. Either way the correction is recorded as zero and counted in rejected().
  void correct() {
    Vec3 d = Vec3::Zero();
    if (samples_ > 0) d = -gain_ * error_ / samples_;
    d.z() = 0.0;
    if (d.norm() > kMaxCorrection) reject(d);
    if (!d.isZero(0.0)) {
      KeyframeMotion shifted = motion_;
      shiftCycle(shifted, cycles_, next_, d);
      try {
        plan_ = planFromKeyframes(m_, shifted, q0_);  // the layer follows plan_ (same object)
        motion_ = std::move(shifted);
      } catch (const ConfigError&) {
        reject(d);
      }
    }
    corrections_.push_back(d);
    error_.setZero();
    samples_ = 0;
    ++next_;
  }

  const Model& m_;
  KeyframeMotion motion_;
  VecX q0_;
  MotionCycles cycles_;
  PlanTrajectory plan_;
  OnlineLayer online_;
  double gain_;
  bool odometry_;
  double window_;
  std::size_t next_ = 0;
  Vec3 error_ = Vec3::Zero();
  int samples_ = 0;
  std::vector<Vec3> corrections_;
  int rejected_ = 0;
  void reject(Vec3& d) {
    d.setZero();
    ++rejected_;
  }
};

}  // namespace dmc::sim
