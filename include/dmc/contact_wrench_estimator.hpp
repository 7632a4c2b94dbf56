// Contact-wrench estimation at parts without force sensors (Fukazawa et al., section IV, eqs. 9-12):
//
//   M(q) qdd + g(q) + offset = tau + J_est(q)^T w_est + J_sen(q)^T w_sen + eps,
//   minimize ||eps||^2_Weq + ||w_est||^2_Ww   subject to   C_w w_est <= d_w,
//
// where tau is the measured joint torque (Kt r i from the joint currents; zero on the free-flyer rows),
// w_sen the F/T readings, qdd the root acceleration (IMU) and the filtered second derivative of the joint
// angles, and C_w the contact wrench cone (ContactWrenchCone: friction pyramid, the CoP inside the contact
// rectangle, torsion and f_z >= 0, f_z <= f_max). Coriolis and centrifugal terms are neglected as in the paper; `coriolis = true` adds them
// (M qdd + C(q, v) v + g through RNEA with the velocity). `offset` absorbs model errors and is calibrated
// while the estimated contacts are known to be free (calibrateOffset).
//
// Wrenches are in each contact's (or sensor's) local frame, [f; n], moment about the frame origin. Only the
// contacts flagged active (those in the plan) are estimated; the others are zero. The free-flyer rows carry
// no actuator, so they are the most informative (no gear friction): they get their own weight.
//
// Observability: two contacts on the two thighs bring 12 unknowns against 12 informative rows (root and
// both hips), and one combination (mostly a squeeze between the contacts, with some normal force in it) has
// a singular value ~1e-3 of the others. The regularization settles it; by default it pulls towards zero
// (the paper's ||w_est||_Ww), and setPrior() pulls towards a better guess instead (the plan's reference
// wrench), so a well-planned load split is kept where the dynamics cannot tell.
#pragma once

#include "config_check.hpp"
#include "contact_wrench_cone.hpp"
#include "data.hpp"
#include "jacobian.hpp"
#include "model.hpp"
#include "qp.hpp"
#include "rnea.hpp"

#include <vector>

namespace dmc {

struct EstimatedContact {
  Index frame = kInvalidIndex;
  double sizeX = 0.1, sizeY = 0.1;  ///< rectangle, m
  double friction = 0.8;
  double fzMax = 5000.0;            ///< N
};

struct ContactWrenchEstimatorConfig {
  double rootForceWeight = 1.0;     ///< W_eq on the free-flyer force rows, per N^2
  double rootMomentWeight = 1.0;    ///< on the free-flyer moment rows, per (N m)^2
  double jointWeight = 0.05;        ///< on the joint rows, per (N m)^2 (per N^2 for prismatic): they
                                    ///< include gear friction the model lacks
  double forceRegularization = 1e-6;   ///< W_w on forces, per N^2 (> 0: it keeps the QP strictly convex)
  double momentRegularization = 1e-4;  ///< W_w on moments, per (N m)^2 (> 0)
  bool coriolis = false;

  /// Throws ConfigError naming the first bad field, its rule, unit and value.
  void check() const {
    config_check::Fields("ContactWrenchEstimatorConfig")
        .nonNegative({{"rootForceWeight", rootForceWeight, "per N^2"}, {"rootMomentWeight", rootMomentWeight, "per (N m)^2"},
                      {"jointWeight", jointWeight, "per (N m)^2"}})
        .positive({{"forceRegularization", forceRegularization, "per N^2"},
                   {"momentRegularization", momentRegularization, "per (N m)^2"}});
  }
};

class ContactWrenchEstimator {
 public:
  /// `sensorFrames`: the frames of the F/T sensors whose readings are given to estimate().
  ContactWrenchEstimator(const Model& m, std::vector<EstimatedContact> contacts, std::vector<Index> sensorFrames,
                         const ContactWrenchEstimatorConfig& c = {})
      : m_(m), d_(m), c_(c), contacts_(std::move(contacts)), sensors_(std::move(sensorFrames)),
        qp_(6 * static_cast<int>(contacts_.size()), 0, 12 * static_cast<int>(contacts_.size())) {
    c_.check();
    const int nc = static_cast<int>(contacts_.size());
    for (const auto& e : contacts_)
      if (e.frame < 0 || e.frame >= static_cast<Index>(m.frames.size()))
        throw std::invalid_argument("ContactWrenchEstimator: bad contact frame " + std::to_string(e.frame));
    for (Index f : sensors_)
      if (f < 0 || f >= static_cast<Index>(m.frames.size()))
        throw std::invalid_argument("ContactWrenchEstimator: bad sensor frame " + std::to_string(f));
    offset_ = VecX::Zero(m.nv);
    b_ = VecX::Zero(m.nv);
    weq_ = VecX::Constant(m.nv, c_.jointWeight);
    if (m.hasFreeFlyer()) {
      weq_.head<3>().setConstant(c_.rootForceWeight);
      weq_.segment<3>(3).setConstant(c_.rootMomentWeight);
    }
    J_ = Mat6X::Zero(6, m.nv);
    G_ = MatX::Zero(m.nv, 6 * nc);
    WG_ = MatX::Zero(m.nv, 6 * nc);
    H_ = MatX::Zero(6 * nc, 6 * nc);
    g_ = VecX::Zero(6 * nc);
    x_ = VecX::Zero(6 * nc);
    C_ = MatX::Zero(12 * nc, 6 * nc);
    dvec_ = VecX::Zero(12 * nc);
    eps_ = VecX::Zero(m.nv);
    calib_ = VecX::Zero(m.nv);
    zeroV_ = VecX::Zero(m.nv);
    fext_.resize(sensors_.size());
    prior_.assign(contacts_.size(), Vec6::Zero());
    qp_.setWarmStart(true);
  }

  const ContactWrenchEstimatorConfig& config() const { return c_; }
  int numContacts() const { return static_cast<int>(contacts_.size()); }

  /// One estimate. `tau` (size nv): measured generalized forces, zero on the root; `sensorWrenches` one per
  /// sensor frame (local). `active[k]`: contact k is in the plan. `out[k]` receives each contact's wrench
  /// (zero when inactive). Returns the QP status; on failure `out` keeps its previous values.
  QpStatus estimate(ConstVecRef q, ConstVecRef v, ConstVecRef qdd, ConstVecRef tau, const Vec6* sensorWrenches,
                    const bool* active, Vec6* out) {
    computeResidualBase(q, v, qdd, tau, sensorWrenches);
    // Variables: the six components of each active contact.
    int n = 0;
    bool jacobians = false;
    for (int k = 0; k < numContacts(); ++k) {
      if (!active[k]) continue;
      if (!jacobians) computeJointJacobians(m_, d_, q);
      jacobians = true;
      getFrameJacobian(m_, d_, contacts_[k].frame, ReferenceFrame::Local, J_);
      G_.block(0, n, m_.nv, 6) = J_.transpose();
      n += 6;
    }
    if (n == 0) {
      eps_ = -b_;
      for (int k = 0; k < numContacts(); ++k) out[k].setZero();
      return QpStatus::Optimal;
    }
    // eps = J^T w - b_ (sign: b_ = M qdd + g + offset - tau - J_sen^T w_sen). Cost eps^T Weq eps + w^T Ww w.
    auto G = G_.leftCols(n);
    auto WG = WG_.leftCols(n);
    WG.noalias() = weq_.asDiagonal() * G;
    auto H = H_.topLeftCorner(n, n);
    H.noalias() = 2.0 * G.transpose() * WG;
    for (int i = 0; i < n; ++i) H(i, i) += 2.0 * (i % 6 < 3 ? c_.forceRegularization : c_.momentRegularization);
    auto g = g_.head(n);
    g.noalias() = -2.0 * WG.transpose() * b_;
    {
      int c0 = 0;
      for (int k = 0; k < numContacts(); ++k) {
        if (!active[k]) continue;
        for (int i = 0; i < 6; ++i)
          g[c0 + i] -= 2.0 * (i < 3 ? c_.forceRegularization : c_.momentRegularization) * prior_[k][i];
        c0 += 6;
      }
    }
    int rows = 0, col = 0;
    C_.topRows(12 * (n / 6)).setZero();
    for (int k = 0; k < numContacts(); ++k) {
      if (!active[k]) continue;
      addLimits(contacts_[k], col, rows);
      col += 6;
    }
    auto x = x_.head(n);
    const QpStatus st = qp_.solve(H, g, H_.topLeftCorner(0, n), g_.head(0), C_.topLeftCorner(rows, n), dvec_.head(rows), x);
    if (st != QpStatus::Optimal) return st;
    col = 0;
    for (int k = 0; k < numContacts(); ++k) {
      if (!active[k]) { out[k].setZero(); continue; }
      out[k] = x.segment<6>(col);
      col += 6;
    }
    eps_.noalias() = G * x;
    eps_ -= b_;
    return st;
  }

  /// Offset calibration: call while every estimated contact is free (in the air, or before contact), once
  /// per cycle with the same measurements as estimate(); finishOffsetCalibration() sets offset to the mean
  /// residual. Returns the number of samples taken. A sample whose residual is not finite (a NaN
  /// measurement) is skipped and counted (offsetSamplesSkipped): one would make the mean, and so every later
  /// estimate, NaN for good.
  int addOffsetSample(ConstVecRef q, ConstVecRef v, ConstVecRef qdd, ConstVecRef tau, const Vec6* sensorWrenches) {
    computeResidualBase(q, v, qdd, tau, sensorWrenches);
    if (!b_.allFinite()) {
      ++calibSkipped_;
      return calibSamples_;
    }
    calib_ += b_;
    calib_ -= offset_;  // the residual without the current offset
    return ++calibSamples_;
  }
  /// Sets the offset to the samples' mean residual and returns true; with no sample (or a non-finite mean)
  /// the offset is kept and it returns false. Either way the samples and the skipped count start again.
  bool finishOffsetCalibration() {
    bool set = false;
    if (calibSamples_ > 0) {
      const VecX mean = -calib_ / calibSamples_;
      set = mean.allFinite();
      if (set) offset_ = mean;
    }
    calib_.setZero();
    calibSamples_ = 0;
    calibSkipped_ = 0;
    return set;
  }
  /// The samples addOffsetSample skipped since the last finishOffsetCalibration.
  int offsetSamplesSkipped() const { return calibSkipped_; }
  /// Size nv and finite, else std::invalid_argument.
  void setOffset(const VecX& o) {
    DMC_CHECK_ARGUMENT_SIZE(o.size(), m_.nv, "ContactWrenchEstimator::setOffset: offset");
    if (!o.allFinite()) throw std::invalid_argument("ContactWrenchEstimator::setOffset: offset is not finite");
    offset_ = o;
  }
  /// The wrench the regularization pulls contact k towards (local frame; zero by default).
  void setPrior(int k, const Vec6& w) { prior_.at(static_cast<std::size_t>(k)) = w; }
  const VecX& offset() const { return offset_; }
  /// eps of the last estimate (generalized forces, N / N m).
  const VecX& residual() const { return eps_; }
  int iterations() const { return qp_.iterations(); }

 private:
  /// b_ = M qdd + g (+ C v) + offset - tau - J_sen^T w_sen, through RNEA with the sensor wrenches applied.
  void computeResidualBase(ConstVecRef q, ConstVecRef v, ConstVecRef qdd, ConstVecRef tau, const Vec6* ws) {
    DMC_CHECK_ARGUMENT_SIZE(q.size(), m_.nq, "ContactWrenchEstimator: q");
    DMC_CHECK_ARGUMENT_SIZE(v.size(), m_.nv, "ContactWrenchEstimator: v");
    DMC_CHECK_ARGUMENT_SIZE(qdd.size(), m_.nv, "ContactWrenchEstimator: qdd");
    DMC_CHECK_ARGUMENT_SIZE(tau.size(), m_.nv, "ContactWrenchEstimator: tau");
    for (std::size_t i = 0; i < sensors_.size(); ++i) {
      fext_[i].frame = sensors_[i];
      fext_[i].wrench = Force(ws[i].head<3>(), ws[i].tail<3>());
      fext_[i].reference = ReferenceFrame::Local;
    }
    // RNEA with external wrenches gives M qdd + g (+ C v) - J^T w.
    if (c_.coriolis) rnea(m_, d_, q, v, qdd, fext_.data(), fext_.size());
    else rnea(m_, d_, q, zeroV_, qdd, fext_.data(), fext_.size());
    b_ = d_.tau;
    b_ += offset_;
    b_ -= tau;
  }

  /// C_w w <= d_w of contact e (its wrench in columns col..col+5): the contact wrench cone with f_z >= 0.
  void addLimits(const EstimatedContact& e, int col, int& rows) {
    const ContactWrenchCone cone{e.friction, e.sizeX, e.sizeY, 0.0, e.fzMax};
    cone.forEachRow([&](const Vec6& a, double d) {
      C_.block<1, 6>(rows, col) = a.transpose();
      dvec_[rows++] = d;
    });
  }

  const Model& m_;
  Data d_;
  ContactWrenchEstimatorConfig c_;
  std::vector<EstimatedContact> contacts_;
  std::vector<Index> sensors_;
  std::vector<FrameWrench> fext_;
  std::vector<Vec6> prior_;
  QpSolver qp_;
  VecX offset_, b_, weq_, g_, x_, dvec_, eps_, calib_, zeroV_;
  Mat6X J_;
  MatX G_, WG_, H_, C_;
  int calibSamples_ = 0, calibSkipped_ = 0;
};

}  // namespace dmc
