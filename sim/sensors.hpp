// The whole-body layer's sensors in the co-simulation: 6-axis force/torque sensors and IMUs, sampled at the
// frame rate from the plant's truth with white Gaussian noise and a constant bias drawn once per run. Every
// draw comes from one seeded generator, in a fixed order, so a seed gives bit-identical readings.
//
// The plant errors (plant_errors.hpp) add per-axis F/T gains, bias drifts (random walks from the start-up
// calibration on, from a generator of their own, so that they leave the noise's draws unchanged) and each
// IMU's mounting tilt.
#pragma once

#include "gaussian.hpp"
#include "plant.hpp"
#include "plant_errors.hpp"

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

namespace dmc::sim {

/// Standard deviations (white noise per sample; bias drawn once per run).
struct SensorNoise {
  double forceN = 1.0;          ///< F/T force noise, N (a JAXON-class 6-axis sensor at 500 Hz)
  double momentNm = 0.05;       ///< F/T moment noise, Nm
  double forceBiasN = 0.0;      ///< F/T force offset (0: calibrated at start, as on the robot)
  double momentBiasNm = 0.0;
  double accelMps2 = 0.02;      ///< accelerometer noise, m/s^2
  double accelBiasMps2 = 0.05;  ///< accelerometer bias, m/s^2
  double gyroRadps = 0.002;     ///< gyro noise, rad/s
  double gyroBiasRadps = 0.002; ///< gyro bias, rad/s
};

struct ImuReading {
  Vec3 accel = Vec3::Zero();  ///< specific force in the IMU frame, m/s^2
  Vec3 gyro = Vec3::Zero();   ///< angular velocity in the IMU frame, rad/s
};

/// One frame's sensor data, as the whole-body layer receives it.
struct SensorReadings {
  double t = 0.0;
  std::vector<Vec6> forceSensors;  ///< model.forceSensors order; sensor frame, [f; n] (see Plant)
  std::vector<ImuReading> imus;    ///< model.imus order
};

class SensorModel {
 public:
  SensorModel(const Model& m, const SensorNoise& noise, std::uint64_t seed, const PlantErrors& errors = {})
      : n_(noise), e_(errors) {
    for (const ForceSensor& f : m.forceSensors) gain_.push_back(e_.ftGain(f.name));
    for (const Imu& u : m.imus) mount_.push_back(exp3(e_.imuTilt(u.name)));
    for (const Vec6& g : gain_) gains_ = gains_ || g != Vec6::Ones();
    for (const Mat3& R : mount_) tilts_ = tilts_ || R != Mat3::Identity();
    reset(m, seed);
  }

  void reset(const Model& m, std::uint64_t seed) {
    rng_.seed(seed ^ 0x5e5e5e5e5e5e5e5eULL);
    drift_.reseed(e_.seedOr(seed) ^ 0xd41f7d41f7d41f7dULL);
    ftWalk_.assign(m.forceSensors.size(), Vec6::Zero());
    accelWalk_.assign(m.imus.size(), Vec3::Zero());
    gyroWalk_.assign(m.imus.size(), Vec3::Zero());
    lastSample_ = NAN;
    gauss_.reset();
    ftBias_.assign(m.forceSensors.size(), Vec6::Zero());
    accelBias_.assign(m.imus.size(), Vec3::Zero());
    gyroBias_.assign(m.imus.size(), Vec3::Zero());
    for (auto& b : ftBias_)
      for (int i = 0; i < 6; ++i) b[i] = (i < 3 ? n_.forceBiasN : n_.momentBiasNm) * gauss_(rng_);
    for (auto& b : accelBias_) b = n_.accelBiasMps2 * draw3();
    for (auto& b : gyroBias_) b = n_.gyroBiasRadps * draw3();
  }

  void sample(Plant& p, SensorReadings& out) {
    out.t = p.time();
    drift(std::isnan(lastSample_) ? 0.0 : out.t - lastSample_);
    lastSample_ = out.t;
    const auto& w = p.forceSensorWrenches();
    out.forceSensors.resize(w.size());
    for (std::size_t k = 0; k < w.size(); ++k) {
      out.forceSensors[k] = (gains_ ? Vec6(gain_[k].cwiseProduct(w[k])) : w[k]) + ftBias_[k] + ftWalk_[k];
      for (int i = 0; i < 6; ++i) out.forceSensors[k][i] += (i < 3 ? n_.forceN : n_.momentNm) * gauss_(rng_);
    }
    const auto& imu = p.imus();
    out.imus.resize(imu.size());
    for (std::size_t k = 0; k < imu.size(); ++k) {
      // A tilted mounting senses the IMU frame's vectors in its own axes.
      const Vec3 a = tilts_ ? Vec3(mount_[k].transpose() * imu[k].specificForce) : imu[k].specificForce;
      const Vec3 g = tilts_ ? Vec3(mount_[k].transpose() * imu[k].angularVelocity) : imu[k].angularVelocity;
      out.imus[k].accel = a + accelBias_[k] + accelWalk_[k] + n_.accelMps2 * draw3();
      out.imus[k].gyro = g + gyroBias_[k] + gyroWalk_[k] + n_.gyroRadps * draw3();
    }
  }

  const SensorNoise& noise() const { return n_; }

 private:
  /// The bias random walks over `dt` seconds (zero walks draw nothing).
  void drift(double dt) {
    if (!(dt > 0.0)) return;
    const double r = std::sqrt(dt);
    for (auto& b : ftWalk_)
      if (e_.ftForceWalk > 0 || e_.ftMomentWalk > 0)
        for (int i = 0; i < 6; ++i) b[i] += (i < 3 ? e_.ftForceWalk : e_.ftMomentWalk) * r * drift_();
    for (std::size_t k = 0; k < accelWalk_.size(); ++k) {
      if (e_.accelBiasWalk > 0)
        for (int i = 0; i < 3; ++i) accelWalk_[k][i] += e_.accelBiasWalk * r * drift_();
      if (e_.gyroBiasWalk > 0)
        for (int i = 0; i < 3; ++i) gyroWalk_[k][i] += e_.gyroBiasWalk * r * drift_();
    }
  }

  Vec3 draw3() {
    const double x = gauss_(rng_), y = gauss_(rng_), z = gauss_(rng_);  // sequenced: fixed draw order
    return {x, y, z};
  }
  SensorNoise n_;
  PlantErrors e_;
  std::vector<Vec6> gain_;   ///< per force sensor
  std::vector<Mat3> mount_;  ///< per IMU: its sensing axes in the IMU frame
  bool gains_ = false, tilts_ = false;  ///< any gain other than 1, any tilt
  std::vector<Vec6> ftWalk_;
  std::vector<Vec3> accelWalk_, gyroWalk_;
  double lastSample_ = NAN;
  Gaussian drift_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> gauss_{0.0, 1.0};
  std::vector<Vec6> ftBias_;
  std::vector<Vec3> accelBias_, gyroBias_;
};

}  // namespace dmc::sim
