#include "metrics.hpp"

#include "online_layer.hpp"

extern "C" {
#include "dmc_fw/frame_si.h"
}

#include <algorithm>

namespace dmc::sim {

Metrics::Metrics(const Model& m, const std::vector<Index>& jointBodies, bool online, const MetricsOptions& o)
    : m_(m), bodies_(jointBodies), online_(online), o_(o), slip_(m.contacts.size(), 0.0), peak_(m.contacts.size(), 0.0),
      fzSum_(m.contacts.size(), 0.0), anchor_(m.contacts.size(), Vec3::Zero()), loaded_(m.contacts.size(), false),
      planned_(m.contacts.size(), true), madeAt_(m.contacts.size(), -INFINITY), peakFz_(m.forceSensors.size(), 0.0),
      peakF_(m.forceSensors.size(), 0.0) {}

void Metrics::frame(const Frame& f) {
  for (std::size_t k = 0; k < m_.contacts.size() && k < f.contacts.size(); ++k) fzSum_[k] += f.contacts[k].force.z();
  if (online_) {
    estimationErrors(f);
    onlineHealth(f);
  }
  contactFigures(f);
  jointFigures(f);
  ++frames_;
}

/// The online system's estimated normal forces against the truth, and its ZMP tracking.
void Metrics::estimationErrors(const Frame& f) {
  const OnlineSystemLog& L = f.online->system().log();
  const auto& truth = f.contacts;
  for (std::size_t k = 0; k < m_.contacts.size() && k < truth.size(); ++k) {
    const bool inContact = f.online->plan().contacts[k].inContact;
    if (inContact && !planned_[k]) madeAt_[k] = f.t;
    planned_[k] = inContact;
    if (f.t < o_.start || m_.contacts[k].sensed() || !inContact) continue;
    const Mat3& R = f.data.oMf[m_.contacts[k].frame].R;  // the true normal: contact frame z
    const double e = L.measured[k][2] - (R.transpose() * truth[k].force).z();
    estimation_.add(e);
    if (f.t - madeAt_[k] <= o_.landingWindow) landing_.add(e);
  }
  if (L.zmpValid && f.t >= o_.start) zmp_.addSquared((L.zmpMeas - L.zmpModified).head<2>().squaredNorm());
}

/// The whole-body layer's refusals and fallbacks of this period (the cumulative ones: their latest count).
void Metrics::onlineHealth(const Frame& f) {
  const OnlineSystemLog& L = f.online->system().log();
  OnlineHealth& h = health_;
  ++h.periods;
  h.planRefusals = L.planRefusals;
  h.zmpRefHeld += L.zmpRefValid ? 0 : 1;
  h.heldJointSamples += L.heldJointSamples;
  h.imuSkipped += L.imuSkipped ? 1 : 0;
  h.nonFiniteForceSensors += L.nonFiniteForceSensors;
  const bool fallback = L.distribution == DistributionStatus::Fallback || L.distribution == DistributionStatus::InvalidInput;
  h.distributionNotOptimal += L.distribution != DistributionStatus::Optimal ? 1 : 0;
  h.distributionFallback += fallback ? 1 : 0;
  h.estimationNotOptimal += L.estimation != QpStatus::Optimal ? 1 : 0;
  h.commandConversionFailures = f.online->conversionFailures();
}

/// Peak forces of every contact, and the slip of the loaded sensed ones.
void Metrics::contactFigures(const Frame& f) {
  for (std::size_t k = 0; k < m_.contacts.size() && k < f.contacts.size(); ++k) {
    const double force = f.contacts[k].force.norm();
    peak_[k] = std::max(peak_[k], force);
    if (!m_.contacts[k].sensed()) continue;
    const bool loaded = force > o_.slipLoadN && (!online_ || f.online->plan().contacts[k].inContact);
    const Vec3 o = f.data.oMf[m_.contacts[k].frame].p;
    // Net displacement from where the contact was when it became loaded (a path length would add up
    // the structure's vibration).
    if (loaded && !loaded_[k]) anchor_[k] = o;
    if (loaded) slip_[k] = std::max(slip_[k], (o - anchor_[k]).head<2>().norm());
    loaded_[k] = loaded;
  }
}

/// Limits hit, velocity ratio and effort, from the state frames and the applied torques.
void Metrics::jointFigures(const Frame& f) {
  bool limited = false;
  double e = 0.0;
  for (std::size_t j = 0; j < f.joints.size(); ++j) {
    limited = limited || (f.joints[j].limits & (DMC_FW_LIMIT_TORQUE | DMC_FW_LIMIT_CURRENT));
    const Index iv = m_.idxV[bodies_[j]];
    const double dq = dmc_fw_q16_to_si(f.joints[j].dq_q16);
    if (std::isfinite(m_.velocityLimit[iv]) && m_.velocityLimit[iv] > 0)
      velocityRatioMax_ = std::max(velocityRatioMax_, std::abs(dq) / m_.velocityLimit[iv]);
    if (std::isfinite(m_.effortLimit[iv]) && m_.effortLimit[iv] > 0) {
      const double r = f.appliedTorques[static_cast<Eigen::Index>(j)] / m_.effortLimit[iv];
      e += r * r;
    }
  }
  if (limited) ++limitedFrames_;
  if (!f.joints.empty()) effortSum_ += e / static_cast<double>(f.joints.size());
}

void Metrics::mechanicalStep(const std::vector<Vec6>& w) {
  for (std::size_t i = 0; i < w.size(); ++i) {
    peakFz_[i] = std::max(peakFz_[i], w[i][2]);
    peakF_[i] = std::max(peakF_[i], w[i].head<3>().norm());
  }
}

MotionMetrics Metrics::values() const {
  MotionMetrics r;
  for (std::size_t k = 0; k < m_.contacts.size(); ++k) {
    if (m_.contacts[k].sensed() && slip_[k] > r.handSlip) { r.handSlip = slip_[k]; r.handSlipContact = m_.contacts[k].name; }
    if (peak_[k] > r.peakContactForce) { r.peakContactForce = peak_[k]; r.peakContactForceContact = m_.contacts[k].name; }
  }
  r.torqueLimitedFraction = frames_ ? static_cast<double>(limitedFrames_) / frames_ : 0.0;
  r.velocityRatioMax = velocityRatioMax_;
  r.effort = frames_ ? effortSum_ / frames_ : 0.0;
  r.estimationThighFzRms = estimation_.value();
  r.landingThighFzRms = landing_.value();
  r.landingSamples = landing_.n;
  r.zmpTrackingRms = zmp_.value();
  r.online = health_;
  for (std::size_t c = 0; c < fzSum_.size(); ++c)
    r.meanFz.emplace_back(m_.contacts[c].name, fzSum_[c] / static_cast<double>(std::max(1L, frames_)));
  if (o_.sensorPeaks)
    for (std::size_t i = 0; i < peakFz_.size(); ++i) r.forceSensorPeaks.push_back({m_.forceSensors[i].name, peakFz_[i], peakF_[i]});
  return r;
}

}  // namespace dmc::sim
