// Task-level feedback for a cyclic keyframe motion (issue 16, "tolerate and correct"): before each cycle
// the layer measures how far the robot really moved, from its own sensing -- the online system's estimate
// of the pelvis (joint encoders and IMU, the root anchored so that the planted contacts sit where planned)
// against the plan's -- and re-plans the rest of the motion so that this cycle's pelvis shift and hand steps make
// up `gain` times the difference in x and y (world). Only keyframes after the correction instant change,
// so the plan in force so far is not touched: the samples up to the cycle's first keyframe are the old
// plan's.
//
// What it cannot see: a contact that slides (the anchoring assumes planted contacts stay put), and errors
// that move the body and its kinematics alike.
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

/// Moves cycle `c`'s pelvis shift and its hand steps by d (world, m), and everything after them: the root
/// from the cycle's first keyframe that moves it on, each placed contact from the first keyframe that
/// moves it on (so a planted hand stays where it is until it steps).
inline void shiftCycle(KeyframeMotion& mo, const MotionCycles& cycles, std::size_t c, const Vec3& d) {
  auto& kf = mo.keyframes;
  const std::size_t k0 = cycles.first.at(c);
  std::size_t kr = k0;
  while (kr < kf.size() && kf[kr].root == kf[kr - 1].root) ++kr;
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
  /// `plan` is planFromKeyframes(m, motion, q0); `window` (s): the pelvis error is averaged over this long
  /// before each cycle starts.
  CycleFeedbackLayer(const Model& m, const ControllerSettings& c, KeyframeMotion motion, VecX q0, PlanTrajectory plan,
                     double gain, double window = 0.2)
      : m_(m), motion_(std::move(motion)), q0_(std::move(q0)), cycles_(motion_), plan_(std::move(plan)),
        online_(m, c, plan_, c.stabilizer), gain_(gain), window_(window) {}

  void update(double t, const std::vector<dmc_fw_state_frame>& joints, const SensorReadings& s,
              std::vector<dmc_fw_command>& cmd) override {
    if (next_ < cycles_.start.size() && t >= cycles_.start[next_]) correct();
    online_.update(t, joints, s, cmd);
    if (next_ < cycles_.start.size() && t >= cycles_.start[next_] - window_) {
      error_ += online_.system().estimatedConfiguration().head<3>() - online_.plan().q.head<3>();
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
  double gain_, window_;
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
