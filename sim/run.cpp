#include "run.hpp"

#include "../src/config/json.hpp"

#include "posture.hpp"
#include "keyframes.hpp"
#include "online_layer.hpp"
#include "posture_hold.hpp"

#include <dmc/forward_kinematics.hpp>
#include <dmc/urdf.hpp>
#include <dmc/zmp.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>

namespace dmc::sim {
namespace {

/// The true ZMP (eq. 1 on every true contact wrench) at the height of the touching unsensed contacts (the
/// paper's rule: the thighs), else of the touching sensed ones, else the ground. NaN while airborne.
Vec3 trueZmp(const Model& m, Data& d, const VecX& q, const std::vector<ContactTruth>& truth) {
  forwardKinematics(m, d, q);
  updateFramePlacements(m, d);
  ZmpAccumulator acc;
  double hUnsensed = 0, hSensed = 0;
  int nUnsensed = 0, nSensed = 0;
  for (std::size_t c = 0; c < truth.size(); ++c) {
    if (c < m.contacts.size()) {
      const Vec3 o = d.oMf[m.contacts[c].frame].p;
      acc.add(o, truth[c].force, truth[c].moment);
      if (truth[c].activePoints > 0) {
        if (m.contacts[c].sensed()) { hSensed += o.z(); ++nSensed; }
        else { hUnsensed += o.z(); ++nUnsensed; }
      }
    } else {
      acc.add(Vec3::Zero(), truth[c].force, truth[c].moment);  // unnamed spheres: moment about the origin
    }
  }
  const double h = nUnsensed ? hUnsensed / nUnsensed : nSensed ? hSensed / nSensed : 0.0;
  Vec3 z = Vec3::Constant(NAN);
  acc.zmp(h, 1.0, z);
  return z;
}

struct FileCloser {
  void operator()(std::FILE* f) const { if (f) std::fclose(f); }
};

/// Logs one row per frame, at the frame instant, from inside the loop: the truth and what the whole-body
/// layer was given are sampled at the same time. Columns are name_unit; "true" is the simulator's ground
/// truth, "meas" what the whole-body layer saw.
class FrameLogger : public WholeBodyLayer {
 public:
  FrameLogger(const Model& m, const SceneParams& scene, Cosim& cs, WholeBodyLayer& inner, const OnlineLayer* online,
              const std::string& path)
      : m_(m), cs_(cs), inner_(inner), online_(online), d_(m),
        file_(std::fopen(path.c_str(), "w")), nPendulums_(scene.pendulums.size()) {
    if (!file_) throw std::runtime_error(path + ": cannot be written");
    std::vector<std::string> cols{"t_s"};
    auto add = [&](const std::string& prefix, std::initializer_list<const char*> names, const std::string& unit) {
      for (const char* n : names) cols.push_back(prefix + n + unit);
    };
    add("root_", {"x", "y", "z"}, "_m");
    add("root_", {"qx", "qy", "qz", "qw"}, "");
    add("root_", {"vx", "vy", "vz"}, "_local_mps");
    add("root_", {"wx", "wy", "wz"}, "_local_radps");
    add("zmp_", {"x", "y", "z"}, "_true_m");
    // Contact wrenches in world axes, moments about the contact frame's origin ("other": about the world's).
    for (const auto& c : m.contacts) {
      add(c.name + "_", {"fx", "fy", "fz"}, "_true_N");
      add(c.name + "_", {"nx", "ny", "nz"}, "_true_Nm");
    }
    add("other_", {"fx", "fy", "fz"}, "_true_N");
    add("other_", {"nx", "ny", "nz"}, "_true_Nm");
    for (const auto& fs : m.forceSensors)
      for (const std::string kind : {"meas", "true"}) {
        add(fs.name + "_", {"fx", "fy", "fz"}, "_" + kind + "_N");
        add(fs.name + "_", {"nx", "ny", "nz"}, "_" + kind + "_Nm");
      }
    for (const auto& imu : m.imus)
      for (const std::string kind : {"meas", "true"}) {
        add(imu.name + "_", {"ax", "ay", "az"}, "_" + kind + "_mps2");
        add(imu.name + "_", {"gx", "gy", "gz"}, "_" + kind + "_radps");
      }
    add("disturbance_", {"fx", "fy", "fz"}, "_N");
    for (const auto& pp : scene.pendulums) {
      add(pp.name + "_", {"x", "y", "z"}, "_m");
      add(pp.name + "_", {"vx", "vy", "vz"}, "_mps");
    }
    for (Index j : cs.jointBodies()) add(m.jointNames[j] + "_q", {"_true", "_meas"}, "_rad");
    for (Index j : cs.jointBodies()) add(m.jointNames[j] + "_tau", {"_true", "_meas"}, "_Nm");
    if (online_) {
      // The online system's intermediates: ZMPs (planned, measured from sensed + estimated wrenches,
      // modified by the stabilizer), per contact the normal force it measured/estimated and distributed,
      // the QP statuses (0 = optimal) and the stage timings.
      for (const char* z : {"zmp_ref", "zmp_meas", "zmp_mod"}) add(z, {"_x", "_y", "_z"}, "_m");
      add("zmp_meas", {"_valid"}, "");
      add("com", {"_x", "_y", "_z"}, "_m");
      add("com_ref", {"_x", "_y", "_z"}, "_m");
      for (const auto& c : m.contacts) {
        add(c.name + "_fz", {"_plan", "_est", "_com"}, "_N");
        add(c.name + "_in_contact", {"_plan"}, "");
      }
      add("root", {"_x_plan", "_y_plan", "_z_plan"}, "_m");
      for (Index j : cs.jointBodies()) add(m.jointNames[j] + "_q", {"_plan"}, "_rad");
      add("status", {"_distribution", "_estimation"}, "");
      add("time", {"_estimate", "_estimation", "_stabilizer", "_distribution", "_torque", "_total"}, "_us");
    }
    for (std::size_t i = 0; i < cols.size(); ++i) std::fprintf(file_.get(), "%s%s", i ? "," : "", cols[i].c_str());
    std::fprintf(file_.get(), "\n");
    row_.reserve(cols.size());
  }

  void update(double t, const std::vector<dmc_fw_state_frame>& joints, const SensorReadings& seen,
              std::vector<dmc_fw_command>& commands) override {
    inner_.update(t, joints, seen, commands);
    Plant& p = cs_.plant();
    p.getState(q_, v_);
    const auto& truth = p.contacts();
    row_.clear();
    row_.push_back(t);
    for (int i = 0; i < 7; ++i) row_.push_back(q_[i]);
    for (int i = 0; i < 6; ++i) row_.push_back(v_[i]);
    const Vec3 z = trueZmp(m_, d_, q_, truth);
    row_.insert(row_.end(), {z.x(), z.y(), z.z()});
    for (std::size_t c = 0; c < truth.size(); ++c) {
      for (int i = 0; i < 3; ++i) row_.push_back(truth[c].force[i]);
      for (int i = 0; i < 3; ++i) row_.push_back(truth[c].moment[i]);
    }
    const auto& ft = p.forceSensorWrenches();
    for (std::size_t i = 0; i < ft.size(); ++i) {
      for (int a = 0; a < 6; ++a) row_.push_back(seen.forceSensors[i][a]);
      for (int a = 0; a < 6; ++a) row_.push_back(ft[i][a]);
    }
    const auto& imu = p.imus();
    for (std::size_t i = 0; i < imu.size(); ++i) {
      for (int a = 0; a < 3; ++a) row_.push_back(seen.imus[i].accel[a]);
      for (int a = 0; a < 3; ++a) row_.push_back(seen.imus[i].gyro[a]);
      for (int a = 0; a < 3; ++a) row_.push_back(imu[i].specificForce[a]);
      for (int a = 0; a < 3; ++a) row_.push_back(imu[i].angularVelocity[a]);
    }
    const Vec3 push = p.disturbanceForce();
    row_.insert(row_.end(), {push.x(), push.y(), push.z()});
    for (std::size_t k = 0; k < nPendulums_; ++k) {
      const Vec3 x = p.pendulumPosition(k), v = p.pendulumVelocity(k);
      row_.insert(row_.end(), {x.x(), x.y(), x.z(), v.x(), v.y(), v.z()});
    }
    for (std::size_t j = 0; j < joints.size(); ++j) {
      row_.push_back(q_[m_.idxQ[cs_.jointBodies()[j]]]);
      row_.push_back(joints[j].q_q24 / 16777216.0);  // Q24 rad
    }
    for (std::size_t j = 0; j < joints.size(); ++j) {
      row_.push_back(cs_.appliedTorques()[static_cast<Eigen::Index>(j)]);  // mean over the last step
      row_.push_back(joints[j].tau_q16 / 65536.0);  // Q16 Nm: Kt r i from the measured current
    }
    if (online_) {
      const OnlineSystemLog& L = online_->system().log();
      for (const Vec3* z : {&L.zmpRef, &L.zmpMeas, &L.zmpModified}) row_.insert(row_.end(), {z->x(), z->y(), z->z()});
      row_.push_back(L.zmpValid ? 1.0 : 0.0);
      row_.insert(row_.end(), {L.com.x(), L.com.y(), L.com.z(), L.comRef.x(), L.comRef.y(), L.comRef.z()});
      for (std::size_t k = 0; k < m_.contacts.size(); ++k) {
        row_.push_back(online_->plan().contacts[k].wrench[2]);
        row_.push_back(L.measured[k][2]);
        row_.push_back(L.distributed[k][2]);
        row_.push_back(online_->plan().contacts[k].inContact ? 1.0 : 0.0);
      }
      const VecX& qp = online_->plan().q;
      row_.insert(row_.end(), {qp[0], qp[1], qp[2]});
      for (Index j : cs_.jointBodies()) row_.push_back(qp[m_.idxQ[j]]);
      row_.push_back(static_cast<double>(L.distribution));
      row_.push_back(static_cast<double>(L.estimation));
      for (double t : {L.tEstimate, L.tEstimation, L.tStabilizer, L.tDistribution, L.tTorque, L.tTotal}) row_.push_back(1e6 * t);
    }
    for (std::size_t i = 0; i < row_.size(); ++i) std::fprintf(file_.get(), i ? ",%.9g" : "%.6f", row_[i]);
    std::fprintf(file_.get(), "\n");
  }

 private:
  const Model& m_;
  Cosim& cs_;
  WholeBodyLayer& inner_;
  const OnlineLayer* online_;
  Data d_;
  std::unique_ptr<std::FILE, FileCloser> file_;
  std::vector<double> row_;
  VecX q_, v_;
  std::size_t nPendulums_;
};

/// Root-mean-square accumulator; NaN when it saw nothing.
struct Rms {
  double sq = 0.0;
  long n = 0;
  void add(double e) { addSquared(e * e); }
  void addSquared(double e2) {
    sq += e2;
    ++n;
  }
  double value() const { return n ? std::sqrt(sq / static_cast<double>(n)) : NAN; }
};

/// The run's figures, from every frame, whether or not a log is written: the motion's quality (slip, peak
/// forces, limits, effort; from t = 0), the mean true normal force per contact, and, under the online
/// system, the estimation and ZMP-tracking errors from `metricsStart` on (estimated normal force of the
/// unsensed planned contacts against the truth, over all such frames and over the landings: the
/// `landingWindow` seconds after each planned make of an unsensed contact).
class MotionMetrics : public WholeBodyLayer {
 public:
  MotionMetrics(const Model& m, Cosim& cs, WholeBodyLayer& inner, const OnlineLayer* online, double slipLoadN,
                double metricsStart, double landingWindow)
      : m_(m), cs_(cs), inner_(inner), online_(online), slipLoadN_(slipLoadN), metricsStart_(metricsStart),
        landingWindow_(landingWindow), d_(m), slip_(m.contacts.size(), 0.0), peak_(m.contacts.size(), 0.0),
        fzSum_(m.contacts.size(), 0.0), anchor_(m.contacts.size(), Vec3::Zero()), loaded_(m.contacts.size(), false),
        planned_(m.contacts.size(), true), madeAt_(m.contacts.size(), -INFINITY) {}

  void update(double t, const std::vector<dmc_fw_state_frame>& joints, const SensorReadings& seen,
              std::vector<dmc_fw_command>& commands) override {
    inner_.update(t, joints, seen, commands);
    Plant& p = cs_.plant();
    p.getState(q_, v_);
    forwardKinematics(m_, d_, q_);
    updateFramePlacements(m_, d_);
    const auto& truth = p.contacts();
    for (std::size_t k = 0; k < m_.contacts.size() && k < truth.size(); ++k) fzSum_[k] += truth[k].force.z();
    ++samples_;
    if (online_) estimationErrors(t);
    for (std::size_t k = 0; k < m_.contacts.size() && k < truth.size(); ++k) {
      const double f = truth[k].force.norm();
      peak_[k] = std::max(peak_[k], f);
      if (!m_.contacts[k].sensed()) continue;
      const bool loaded = f > slipLoadN_ && (!online_ || online_->plan().contacts[k].inContact);
      const Vec3 o = d_.oMf[m_.contacts[k].frame].p;
      // Net displacement from where the contact was when it became loaded (a path length would add up
      // the structure's vibration).
      if (loaded && !loaded_[k]) anchor_[k] = o;
      if (loaded) slip_[k] = std::max(slip_[k], (o - anchor_[k]).head<2>().norm());
      loaded_[k] = loaded;
    }
    bool limited = false;
    double e = 0.0;
    const auto& bodies = cs_.jointBodies();
    for (std::size_t j = 0; j < joints.size(); ++j) {
      limited = limited || (joints[j].limits & (DMC_FW_LIMIT_TORQUE | DMC_FW_LIMIT_CURRENT));
      const Index iv = m_.idxV[bodies[j]];
      const double dq = joints[j].dq_q16 / 65536.0;  // Q16 rad/s
      if (std::isfinite(m_.velocityLimit[iv]) && m_.velocityLimit[iv] > 0)
        velocityRatioMax_ = std::max(velocityRatioMax_, std::abs(dq) / m_.velocityLimit[iv]);
      if (std::isfinite(m_.effortLimit[iv]) && m_.effortLimit[iv] > 0) {
        const double r = cs_.appliedTorques()[static_cast<Eigen::Index>(j)] / m_.effortLimit[iv];
        e += r * r;
      }
    }
    if (limited) ++limitedFrames_;
    if (!joints.empty()) effortSum_ += e / static_cast<double>(joints.size());
    ++frames_;
  }

  void fill(RunSummary& r) const {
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
    r.meanFz.clear();
    for (std::size_t c = 0; c < fzSum_.size(); ++c)
      r.meanFz.emplace_back(m_.contacts[c].name, fzSum_[c] / static_cast<double>(std::max(1L, samples_)));
  }

 private:
  /// The online system's estimated normal forces against the truth, and its ZMP tracking (FK of the true
  /// state is in d_).
  void estimationErrors(double t) {
    const OnlineSystemLog& L = online_->system().log();
    const auto& truth = cs_.plant().contacts();
    for (std::size_t k = 0; k < m_.contacts.size() && k < truth.size(); ++k) {
      const bool inContact = online_->plan().contacts[k].inContact;
      if (inContact && !planned_[k]) madeAt_[k] = t;
      planned_[k] = inContact;
      if (t < metricsStart_ || m_.contacts[k].sensed() || !inContact) continue;
      const Mat3& R = d_.oMf[m_.contacts[k].frame].R;  // the true normal: contact frame z
      const double e = L.measured[k][2] - (R.transpose() * truth[k].force).z();
      estimation_.add(e);
      if (t - madeAt_[k] <= landingWindow_) landing_.add(e);
    }
    if (L.zmpValid && t >= metricsStart_) zmp_.addSquared((L.zmpMeas - L.zmpModified).head<2>().squaredNorm());
  }

  const Model& m_;
  Cosim& cs_;
  WholeBodyLayer& inner_;
  const OnlineLayer* online_;
  double slipLoadN_, metricsStart_, landingWindow_;
  Data d_;
  std::vector<double> slip_, peak_, fzSum_;
  std::vector<Vec3> anchor_;
  std::vector<bool> loaded_, planned_;
  std::vector<double> madeAt_;  ///< s: the last planned make of each contact
  Rms estimation_, landing_, zmp_;
  long samples_ = 0;
  VecX q_, v_;
  long frames_ = 0, limitedFrames_ = 0;
  double velocityRatioMax_ = 0.0, effortSum_ = 0.0;
};

/// What summary.json needs beside the RunSummary.
struct SummaryExtras {
  const Model& model;
  const Scenario& scenario;
  const std::vector<double>* peakFz;  ///< per force sensor, runs with pendulums
  const std::vector<double>* peakF;
  bool online;
  const PlanTrajectory* plan;  ///< planned runs
  const PlanReport* planReport;
};

/// The run folder's summary.json (every string through the one JSON writer: names are escaped).
void writeSummaryJson(const std::string& path, const RunSummary& r, const SummaryExtras& x) {
  using config::jsonNumber;
  using config::jsonString;
  std::ofstream js(path);
  js << "{\n  \"real_time_factor\": " << jsonNumber(r.realTimeFactor) << ",\n  \"duration_s\": " << jsonNumber(r.duration)
     << ",\n  \"fell\": " << (r.fell ? "true" : "false") << ",\n  \"seed\": " << x.scenario.seed
     << ",\n  \"robot\": {\"name\": " << jsonString(x.model.name) << ", \"mass_kg\": " << jsonNumber(x.model.totalMass())
     << "},\n  \"frames_rejected\": " << r.framesRejected << ",\n  \"firmware_faults\": " << r.faults
     << ",\n  \"faulted_joints\": {";
  for (std::size_t j = 0; j < r.faultedJoints.size(); ++j)
    js << (j ? ", " : "") << jsonString(r.faultedJoints[j].first) << ": " << r.faultedJoints[j].second;
  js << "},\n  \"contacts\": {";
  for (std::size_t c = 0; c < r.meanFz.size(); ++c)
    js << (c ? "," : "") << "\n    " << jsonString(r.meanFz[c].first) << ": {\"mean_fz_N\": " << jsonNumber(r.meanFz[c].second) << "}";
  js << "\n  }";
  if (x.peakFz) {
    js << ",\n  \"force_sensors\": {";
    for (std::size_t i = 0; i < x.peakFz->size(); ++i)
      js << (i ? "," : "") << "\n    " << jsonString(x.model.forceSensors[i].name) << ": {\"peak_fz_N\": "
         << jsonNumber((*x.peakFz)[i]) << ", \"peak_force_N\": " << jsonNumber((*x.peakF)[i]) << "}";
    js << "\n  }";
  }
  if (x.online) {
    js << ",\n  \"estimation\": {\"thigh_fz_rms_N\": " << jsonNumber(r.estimationThighFzRms)
       << ", \"landing_thigh_fz_rms_N\": " << jsonNumber(r.landingThighFzRms) << ", \"landing_samples\": " << r.landingSamples
       << "},\n  \"zmp\": {\"tracking_rms_m\": " << jsonNumber(r.zmpTrackingRms) << "}";
  }
  js << ",\n  \"motion\": {\"hand_slip_m\": " << jsonNumber(r.handSlip) << ", \"hand_slip_contact\": " << jsonString(r.handSlipContact)
     << ", \"peak_contact_force_N\": " << jsonNumber(r.peakContactForce) << ", \"peak_contact_force_contact\": "
     << jsonString(r.peakContactForceContact) << ", \"torque_limited_fraction\": " << jsonNumber(r.torqueLimitedFraction)
     << ", \"velocity_ratio_max\": " << jsonNumber(r.velocityRatioMax) << ", \"effort\": " << jsonNumber(r.effort) << "}";
  if (x.plan) {
    js << ",\n  \"plan\": {\"duration_s\": " << jsonNumber(x.plan->duration()) << ", \"planned_root_dy_m\": "
       << jsonNumber(r.plannedRootDy) << ", \"achieved_root_dy_m\": " << jsonNumber(r.achievedRootDy)
       << ", \"achieved_root_dx_m\": " << jsonNumber(r.achievedRootDx) << ", \"torque_ratio_max\": "
       << jsonNumber(x.planReport->torqueRatioMax) << ", \"torque_ratio_joint\": " << jsonString(x.planReport->torqueRatioJoint)
       << ", \"distribution_not_optimal_samples\": " << x.planReport->distributionNotOptimal << "}";
  }
  js << "\n}\n";
  if (!js) throw std::runtime_error(path + ": cannot be written");
}

}  // namespace

VecX initialConfiguration(const Model& m, const Scenario& s) {
  VecX q = sittingConfiguration(m, s.scene.table);
  for (const auto& [joint, angle] : s.initialJoints) {
    const std::string where = s.path + ": initial_joints." + joint + ": ";
    Index b = -1;
    for (Index k = 1; k < m.nbodies; ++k)
      if (m.jointNames[k] == joint) b = k;
    if (b < 0 || m.jointNv[b] != 1) throw ModelError(where + "the robot has no one-degree-of-freedom joint of that name");
    const Index iq = m.idxQ[b];
    if (!std::isfinite(angle) || angle < m.lowerPositionLimit[iq] || angle > m.upperPositionLimit[iq])
      throw ModelError(where + std::to_string(angle) + " rad is outside the joint's range [" +
                       std::to_string(m.lowerPositionLimit[iq]) + ", " + std::to_string(m.upperPositionLimit[iq]) + "]");
    q[iq] = angle;
  }
  return q;
}

Scenario resolvePendulumAims(const Model& m, const Scenario& s, const VecX& q0) {
  Scenario r = s;
  Data d(m);
  forwardKinematics(m, d, q0);
  updateFramePlacements(m, d);
  for (std::size_t k = 0; k < r.scene.pendulums.size() && k < r.pendulumAim.size(); ++k) {
    if (r.pendulumAim[k].empty()) continue;
    const std::string where = s.path + ": bodies[" + std::to_string(k) + "].aim: ";
    const Index sensor = m.findForceSensor(r.pendulumAim[k]);
    if (sensor == kInvalidIndex) throw ModelError(where + "the robot has no force sensor '" + r.pendulumAim[k] + "'");
    Vec3 outward(0, 0, -1);  // the sensor plane's outward normal, sensor axes
    for (const SensorPlane& sp : r.scene.sensorPlanes)
      if (sp.sensor == r.pendulumAim[k]) outward = sp.outward.normalized();
    const SE3& X = d.oMf[m.forceSensors[sensor].frame];
    const Vec3 n = X.R * outward;
    // The mass meets the plane moving horizontally: the plane must face (nearly) sideways.
    const Vec3 nh(n.x(), n.y(), 0.0);
    if (nh.norm() < std::cos(M_PI / 18))
      throw ModelError(where + "the sensor plane faces " + std::to_string(std::asin(std::min(1.0, std::abs(n.z()))) * 180 / M_PI) +
                       " degrees off the horizontal at the initial posture (at most 10 for a pendulum strike)");
    PendulumParams& p = r.scene.pendulums[k];
    const Vec3 nu = nh.normalized();
    p.pivot = X.p + p.radius * nu + Vec3(0, 0, p.length);
    p.axis = nu.cross(Vec3::UnitZ());  // a positive release angle puts the mass on the outward side
    r.pendulumAim[k].clear();
  }
  return r;
}

RunSummary runScenario(const Scenario& s, const std::string& outDir, bool progress) {
  RunOptions o;
  o.outDir = outDir;
  o.progress = progress;
  return runScenario(s, o);
}

RunSummary runScenario(const Scenario& s, const RunOptions& options) {
  const std::string& outDir = options.outDir;
  const bool progress = options.progress;
  const Model model = urdf::loadRobot(s.robot);
  const std::string urdfPath = urdf::resolveUrdfPath(s.robot);
  const std::pair<const std::vector<std::string>*, const char*> lists[] = {
      {&s.controller.contacts, "contacts"}, {&s.controller.zmpHeightContacts, "zmp_height_contacts"},
      {&s.controller.freeContacts, "free_contacts"}};
  for (const auto& [list, key] : lists)
    for (std::size_t i = 0; i < list->size(); ++i) {
      const std::string where = s.path + ": controller." + key + "[" + std::to_string(i) + "]: ";
      if (!model.hasFrame((*list)[i])) throw ModelError(where + "the robot has no contact '" + (*list)[i] + "'");
      bool known = false;
      for (const auto& c : model.contacts)
        if (c.name == (*list)[i]) {
          known = true;
          if (list == &s.controller.freeContacts && !c.sensed()) throw ModelError(where + "'" + c.name + "' has no force sensor");
        }
      if (!known) throw ModelError(where + "the robot has no contact '" + (*list)[i] + "'");
    }
  for (std::size_t i = 0; i < s.scene.sensorPlanes.size(); ++i) {
    if (model.findForceSensor(s.scene.sensorPlanes[i].sensor) == kInvalidIndex)
      throw ModelError(s.path + ": scene.sensor_planes[" + std::to_string(i) + "].sensor: the robot has no force sensor '" +
                       s.scene.sensorPlanes[i].sensor + "'");
  }
  // A time-varying plan: from keyframes (from the initial posture) or a plan file (which then sets it).
  PlanTrajectory trajectory;
  PlanReport planReport;
  const bool planned = options.plan || !s.planKeyframes.empty() || !s.planFile.empty();
  if (planned && s.controller.mode != DMC_FW_MODE_CURRENT_TORQUE)
    throw ModelError(s.path + ": plan: a plan needs controller.mode torque (the online system)");
  if (options.plan) {
    trajectory = *options.plan;
    planReport = options.planReport;
  } else if (!s.planKeyframes.empty())
    trajectory = planFromKeyframes(model, loadKeyframeMotion(s.planKeyframes), initialConfiguration(model, s), &planReport);
  else if (!s.planFile.empty())
    trajectory = readPlanCsv(model, s.planFile);
  const VecX q0 = planned ? VecX(trajectory.samples[0].q) : initialConfiguration(model, s);
  const Scenario resolved = resolvePendulumAims(model, s, q0);
  Cosim cs(model, urdfPath, resolved.scene, resolved.cosim);
  cs.reset(q0, VecX::Zero(model.nv));
  std::unique_ptr<WholeBodyLayer> layer;
  const OnlineLayer* online = nullptr;
  if (planned) {
    auto o = std::make_unique<OnlineLayer>(model, s.controller, trajectory, s.controller.stabilizer);
    online = o.get();
    layer = std::move(o);
  } else if (s.controller.mode == DMC_FW_MODE_CURRENT_TORQUE) {
    auto o = std::make_unique<OnlineLayer>(model, q0, s.controller, s.controller.contacts, s.controller.stabilizer);
    online = o.get();
    layer = std::move(o);
  } else if (s.controller.compliance) {
    layer = std::make_unique<ComplianceLayer>(model, q0, s.controller, s.controller.contacts);
  } else {
    layer = std::make_unique<PostureHold>(model, q0, s.controller);
  }

  MotionMetrics metrics(model, cs, *layer, online, options.slipLoadN, s.metricsStart, options.landingWindow);
  std::unique_ptr<FrameLogger> logger;
  const bool files = !outDir.empty();
  if (files) {
    std::filesystem::create_directories(outDir);
    std::ofstream(outDir + "/scenario.yaml") << resolvedScenarioYaml(resolved);
    if (planned) writePlanCsv(model, trajectory, outDir + "/plan.csv", "the plan of " + s.path);
    logger = std::make_unique<FrameLogger>(model, s.scene, cs, metrics, online, outDir + "/log.csv");
  }
  WholeBodyLayer& top = files ? static_cast<WholeBodyLayer&>(*logger) : metrics;

  RunSummary r;
  r.duration = s.duration;
  const long steps = static_cast<long>(std::llround(s.duration * s.cosim.tickRate / s.cosim.ticksPerMechanicalStep));
  VecX q, v;
  int shown = -1;
  const auto start = std::chrono::steady_clock::now();
  // Impact runs: the peak of each sensor's true wrench at every mechanical step (the 500 Hz log would cut
  // the top off a peak a few milliseconds wide).
  const bool peaks = !s.scene.pendulums.empty();
  std::vector<double> peakFz(model.forceSensors.size(), 0.0), peakF(model.forceSensors.size(), 0.0);
  for (long k = 0; k < steps; ++k) {
    cs.step(top);
    if (peaks) {
      const std::vector<Vec6>& w = cs.plant().forceSensorWrenches();
      for (std::size_t i = 0; i < w.size(); ++i) {
        peakFz[i] = std::max(peakFz[i], w[i][2]);
        peakF[i] = std::max(peakF[i], w[i].head<3>().norm());
      }
    }
    cs.plant().getState(q, v);
    // Fell: the pelvis dropped 15 cm or tilted more than 45 degrees.
    const Quat Q(q[6], q[3], q[4], q[5]);
    if (q[2] < q0[2] - 0.15 || (Q.normalized().toRotationMatrix().col(2).z() < std::cos(M_PI / 4))) r.fell = true;
    if (r.fell && options.stopOnFall) {
      r.duration = cs.time();  // what was simulated
      break;
    }
    const int pct = static_cast<int>(100 * (k + 1) / steps);
    if (progress && pct != shown) {
      shown = pct;
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::fprintf(stderr, "\r[%-40.*s] %3d%%  t %6.2f s  %.2fx real time", pct * 40 / 100,
                   "########################################", pct, cs.time(), wall > 0 ? cs.time() / wall : 0.0);
    }
  }
  if (progress) std::fprintf(stderr, "\n");
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.realTimeFactor = wall > 0 ? r.duration / wall : 0.0;
  metrics.fill(r);
  cs.plant().getState(q, v);
  r.achievedRootDx = q[0] - q0[0];
  if (planned) {
    // Distances in the world: the root's lateral motion, planned (the plan's last sample minus its first)
    // and achieved (the true root at the end of the run minus at its start).
    r.plannedRootDy = trajectory.samples.back().q[1] - trajectory.samples.front().q[1];
    r.achievedRootDy = q[1] - q0[1];
    r.plannedTorqueRatioMax = planReport.torqueRatioMax;
  }
  r.framesRejected = cs.framesRejected();
  for (std::size_t j = 0; j < cs.firmware().size(); ++j) {
    const unsigned f = cs.firmware()[j].faults;
    r.faults |= f;
    if (f) r.faultedJoints.emplace_back(model.jointNames[cs.jointBodies()[j]], f);
  }
  if (!files) return r;

  SummaryExtras x{model, s, peaks ? &peakFz : nullptr, peaks ? &peakF : nullptr, online != nullptr,
                  planned ? &trajectory : nullptr, &planReport};
  writeSummaryJson(outDir + "/summary.json", r, x);
  return r;
}

}  // namespace dmc::sim
