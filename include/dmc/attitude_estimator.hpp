// Root attitude from the IMU: the gyro integrated on SO(3), its tilt pulled towards the accelerometer's
// gravity direction (a complementary filter; Mahony-style proportional correction). Yaw is not observable
// from gravity; callers take it from elsewhere (OnlineSystem: from the plan). The IMU frame's orientation in
// the root is given, so the estimate is the root's.
#pragma once

#include "spatial.hpp"

#include <cmath>

namespace dmc {

class AttitudeEstimator {
 public:
  /// `tiltGain` (1/s): how fast the tilt follows the accelerometer; 1/gain is the time constant over which
  /// the gyro is trusted. Accelerometer samples whose norm differs from g by more than `accelGate` (relative)
  /// are ignored for the correction (impacts).
  explicit AttitudeEstimator(double tiltGain = 1.0, double accelGate = 0.2) : k_(tiltGain), gate_(accelGate) {}

  void reset(const Mat3& rootInWorld) { R_ = rootInWorld; }
  const Mat3& rotation() const { return R_; }

  /// One sample: gyro (rad/s) and specific force (m/s^2), both in the IMU frame; `imuInRoot` its rotation.
  void update(const Vec3& gyroImu, const Vec3& accelImu, const Mat3& imuInRoot, double dt, double g = 9.80665) {
    if (!gyroImu.allFinite() || !accelImu.allFinite() || !(dt > 0)) return;
    const Vec3 w = imuInRoot * gyroImu;  // root frame
    const Vec3 a = imuInRoot * accelImu;
    Vec3 corr = Vec3::Zero();
    const double n = a.norm();
    if (n > 0 && std::abs(n - g) < gate_ * g) {
      // At rest the specific force points up: a/|a| should equal the predicted up R^T e_z. Turning at
      // k (a/|a| x R^T e_z) moves the prediction towards the measurement (d/dt R^T e_z = R^T e_z x w).
      corr = k_ * (a / n).cross(R_.transpose() * Vec3::UnitZ());
    }
    const Vec3 phi = (w + corr) * dt;
    const double th = phi.norm();
    if (th > 0) R_ = R_ * Eigen::AngleAxisd(th, phi / th).toRotationMatrix();
    // Re-orthonormalize (accumulated round-off).
    const Eigen::Quaterniond q(R_);
    R_ = q.normalized().toRotationMatrix();
  }

  /// Replaces the yaw (about world z) of the estimate by that of `reference`, keeping the tilt.
  static Mat3 withYawOf(const Mat3& estimate, const Mat3& reference) {
    const double ye = std::atan2(estimate(1, 0), estimate(0, 0)), yr = std::atan2(reference(1, 0), reference(0, 0));
    return Eigen::AngleAxisd(yr - ye, Vec3::UnitZ()).toRotationMatrix() * estimate;
  }

 private:
  double k_, gate_;
  Mat3 R_ = Mat3::Identity();
};

}  // namespace dmc
