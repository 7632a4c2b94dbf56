#include "recorder.hpp"

#include "number_format.hpp"

#include "online_layer.hpp"
#include "run.hpp"

#include "../src/config/json.hpp"

extern "C" {
#include "dmc_fw/frame_si.h"
}

#include <dmc/errors.hpp>
#include <dmc/zmp.hpp>

#include <cerrno>
#include <charconv>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace dmc::sim {
namespace {

/// The true ZMP (eq. 1 on every true contact wrench) at the height of the touching unsensed contacts (the
/// paper's rule: the thighs), else of the touching sensed ones, else the ground. NaN while airborne. `d`
/// holds the frame placements of the true configuration.
Vec3 trueZmp(const Model& m, const Data& d, const std::vector<ContactTruth>& truth) {
  ZmpAccumulator acc;
  for (std::size_t c = 0; c < truth.size(); ++c) {
    // Unnamed spheres (beyond the named contacts): their moment is already about the origin.
    const Vec3 o = c < m.contacts.size() ? Vec3(d.oMf[m.contacts[c].frame].p) : Vec3::Zero();
    acc.add(o, truth[c].force, truth[c].moment);
  }
  const double h = zmpPlaneHeight(m, d, [&](std::size_t c) { return c < truth.size() && truth[c].activePoints > 0; });
  Vec3 z = Vec3::Constant(NAN);
  acc.zmp(h, 1.0, z);
  return z;
}

using Get = std::function<double(const LogSample&)>;
using GetVec3 = std::function<Vec3(const LogSample&)>;
using Axes = std::initializer_list<const char*>;

/// The table being built.
struct Table {
  std::vector<LogColumn> cols;
  void add(const std::string& name, const std::string& unit, Get g) { cols.push_back({name, unit, std::move(g)}); }
  /// prefix + axis + qualifier per axis, each reading its component of `g`.
  void vec3(const std::string& prefix, Axes axes, const std::string& qualifier, const std::string& unit, const GetVec3& g) {
    int i = 0;
    for (const char* a : axes) {
      add(prefix + a + qualifier, unit, [g, i](const LogSample& s) { return g(s)[i]; });
      ++i;
    }
  }
  /// A wrench as force (N) and moment (N m) triples.
  void wrench(const std::string& prefix, const std::string& qualifier, const GetVec3& force, const GetVec3& moment) {
    vec3(prefix, {"fx", "fy", "fz"}, qualifier, "N", force);
    vec3(prefix, {"nx", "ny", "nz"}, qualifier, "Nm", moment);
  }
};

Vec3 head(const Vec6& w) { return w.head<3>(); }
Vec3 tail(const Vec6& w) { return w.tail<3>(); }

/// Time, root state, true ZMP and the true contact wrenches (world axes, moments about the contact frame's
/// origin; "other": the unnamed spheres, about the world's).
void stateColumns(Table& t, const Model& m) {
  t.add("t", "s", [](const LogSample& s) { return s.frame->t; });
  for (int i = 0; i < 3; ++i) t.add(std::string("root_") + "xyz"[i], "m", [i](const LogSample& s) { return s.frame->q[i]; });
  for (int i = 0; i < 4; ++i)
    t.add(std::string("root_q") + "xyzw"[i], "", [i](const LogSample& s) { return s.frame->q[3 + i]; });
  for (int i = 0; i < 6; ++i)
    t.add(std::string("root_") + (i < 3 ? "v" : "w") + "xyz"[i % 3] + "_local", i < 3 ? "mps" : "radps",
          [i](const LogSample& s) { return s.frame->v[i]; });
  t.vec3("zmp_", {"x", "y", "z"}, "_true", "m", [](const LogSample& s) { return s.zmp; });
  for (std::size_t c = 0; c <= m.contacts.size(); ++c)
    t.wrench((c < m.contacts.size() ? m.contacts[c].name : std::string("other")) + "_", "_true",
             [c](const LogSample& s) { return s.frame->contacts[c].force; },
             [c](const LogSample& s) { return s.frame->contacts[c].moment; });
}

/// Force sensors and IMUs, measured (what the layer saw) and true.
void sensorColumns(Table& t, const Model& m) {
  for (std::size_t i = 0; i < m.forceSensors.size(); ++i) {
    const std::string p = m.forceSensors[i].name + "_";
    t.wrench(p, "_meas", [i](const LogSample& s) { return head(s.frame->seen.forceSensors[i]); },
             [i](const LogSample& s) { return tail(s.frame->seen.forceSensors[i]); });
    t.wrench(p, "_true", [i](const LogSample& s) { return head((*s.forceSensors)[i]); },
             [i](const LogSample& s) { return tail((*s.forceSensors)[i]); });
  }
  for (std::size_t i = 0; i < m.imus.size(); ++i) {
    const std::string p = m.imus[i].name + "_";
    t.vec3(p, {"ax", "ay", "az"}, "_meas", "mps2", [i](const LogSample& s) { return s.frame->seen.imus[i].accel; });
    t.vec3(p, {"gx", "gy", "gz"}, "_meas", "radps", [i](const LogSample& s) { return s.frame->seen.imus[i].gyro; });
    t.vec3(p, {"ax", "ay", "az"}, "_true", "mps2", [i](const LogSample& s) { return (*s.imus)[i].specificForce; });
    t.vec3(p, {"gx", "gy", "gz"}, "_true", "radps", [i](const LogSample& s) { return (*s.imus)[i].angularVelocity; });
  }
}

/// The disturbance, the pendulums' masses, and per joint its angle and torque, true and measured.
void sceneAndJointColumns(Table& t, const Model& m, const Scenario& sc, const std::vector<Index>& bodies) {
  t.vec3("disturbance_", {"fx", "fy", "fz"}, "", "N", [](const LogSample& s) { return s.disturbance; });
  for (std::size_t k = 0; k < sc.scene.pendulums.size(); ++k) {
    const std::string p = sc.scene.pendulums[k].name + "_";
    t.vec3(p, {"x", "y", "z"}, "", "m", [k](const LogSample& s) { return s.pendulumX[k]; });
    t.vec3(p, {"vx", "vy", "vz"}, "", "mps", [k](const LogSample& s) { return s.pendulumV[k]; });
  }
  for (std::size_t j = 0; j < bodies.size(); ++j) {
    const Index iq = m.idxQ[bodies[j]];
    t.add(m.jointNames[bodies[j]] + "_q_true", "rad", [iq](const LogSample& s) { return s.frame->q[iq]; });
    t.add(m.jointNames[bodies[j]] + "_q_meas", "rad", [j](const LogSample& s) { return dmc_fw_q24_to_si(s.frame->joints[j].q_q24); });
  }
  for (std::size_t j = 0; j < bodies.size(); ++j) {
    const auto e = static_cast<Eigen::Index>(j);
    // True: the mean over the last mechanical step; measured: Kt r i from the measured current.
    t.add(m.jointNames[bodies[j]] + "_tau_true", "Nm", [e](const LogSample& s) { return s.frame->appliedTorques[e]; });
    t.add(m.jointNames[bodies[j]] + "_tau_meas", "Nm", [j](const LogSample& s) { return dmc_fw_q16_to_si(s.frame->joints[j].tau_q16); });
  }
}

const OnlineSystemLog& logOf(const LogSample& s) { return s.frame->online->system().log(); }
const PlanSample& planOf(const LogSample& s) { return s.frame->online->plan(); }

/// The online system's intermediates: ZMPs (planned, measured from sensed + estimated wrenches, modified
/// by the stabilizer), the centre of mass, per contact the normal force planned, measured/estimated and
/// distributed (and the used force's tangential part), the plan's posture, the QP statuses (0 = optimal) and
/// the stage timings.
void onlineColumns(Table& t, const Model& m, const std::vector<Index>& bodies) {
  t.vec3("zmp_ref", {"_x", "_y", "_z"}, "", "m", [](const LogSample& s) { return logOf(s).zmpRef; });
  t.vec3("zmp_meas", {"_x", "_y", "_z"}, "", "m", [](const LogSample& s) { return logOf(s).zmpMeas; });
  t.vec3("zmp_mod", {"_x", "_y", "_z"}, "", "m", [](const LogSample& s) { return logOf(s).zmpModified; });
  t.add("zmp_meas_valid", "", [](const LogSample& s) { return logOf(s).zmpValid ? 1.0 : 0.0; });
  t.vec3("com", {"_x", "_y", "_z"}, "", "m", [](const LogSample& s) { return logOf(s).com; });
  t.vec3("com_ref", {"_x", "_y", "_z"}, "", "m", [](const LogSample& s) { return logOf(s).comRef; });
  for (std::size_t k = 0; k < m.contacts.size(); ++k) {
    const std::string& c = m.contacts[k].name;
    t.add(c + "_fz_plan", "N", [k](const LogSample& s) { return planOf(s).contacts[k].wrench[2]; });
    t.add(c + "_fz_est", "N", [k](const LogSample& s) { return logOf(s).measured[k][2]; });
    t.add(c + "_fz_com", "N", [k](const LogSample& s) { return logOf(s).distributed[k][2]; });
    t.add(c + "_in_contact_plan", "", [k](const LogSample& s) { return planOf(s).contacts[k].inContact ? 1.0 : 0.0; });
  }
  for (int i = 0; i < 3; ++i)
    t.add(std::string("root_") + "xyz"[i] + "_plan", "m", [i](const LogSample& s) { return planOf(s).q[i]; });
  for (Index b : bodies) {
    const Index iq = m.idxQ[b];
    t.add(m.jointNames[b] + "_q_plan", "rad", [iq](const LogSample& s) { return planOf(s).q[iq]; });
  }
  t.add("status_distribution", "", [](const LogSample& s) { return static_cast<double>(logOf(s).distribution); });
  t.add("status_estimation", "", [](const LogSample& s) { return static_cast<double>(logOf(s).estimation); });
  using T = double OnlineSystemLog::*;
  const std::pair<const char*, T> times[] = {
      {"estimate", &OnlineSystemLog::tEstimate},       {"estimation", &OnlineSystemLog::tEstimation},
      {"stabilizer", &OnlineSystemLog::tStabilizer},   {"distribution", &OnlineSystemLog::tDistribution},
      {"torque", &OnlineSystemLog::tTorque},           {"total", &OnlineSystemLog::tTotal}};
  for (const auto& [name, field] : times)
    t.add(std::string("time_") + name, "us", [field = field](const LogSample& s) { return 1e6 * (logOf(s).*field); });
  // Appended, not beside _fz_est, so that every earlier column keeps its place: the tangential part of
  // what the controller used (contact frame), which the replay draws as an arrow beside the true force.
  for (std::size_t k = 0; k < m.contacts.size(); ++k)
    for (int i = 0; i < 2; ++i)
      t.add(m.contacts[k].name + "_f" + "xy"[i] + "_est", "N", [k, i](const LogSample& s) { return logOf(s).measured[k][i]; });
  // Appended too: the contact states the online system used (the detection's, or the plan's without it).
  for (std::size_t k = 0; k < m.contacts.size(); ++k)
    t.add(m.contacts[k].name + "_detected", "", [k](const LogSample& s) { return static_cast<double>(logOf(s).detected[k]); });
  // Appended too: the root position the controller estimated (anchored on the plan's contacts) and the
  // contact odometry's (anchored where the contacts touched down), against root_*_plan and the truth.
  for (int i = 0; i < 3; ++i) {
    t.add(std::string("root_") + "xyz"[i] + "_est", "m", [i](const LogSample& s) { return logOf(s).qEstimate[i]; });
    t.add(std::string("root_") + "xyz"[i] + "_odom", "m", [i](const LogSample& s) { return logOf(s).rootOdometry[i]; });
  }
  // Appended too: the model-error estimate (controller.com_offset; zero when off).
  for (int i = 0; i < 2; ++i)
    t.add(std::string("com_offset_") + "xy"[i], "m", [i](const LogSample& s) { return logOf(s).comOffset[i]; });
  // Appended too: this period's plan sample refused (the last accepted one held), its reference ZMP valid.
  t.add("plan_refused", "", [](const LogSample& s) { return logOf(s).planRefused ? 1.0 : 0.0; });
  t.add("zmp_ref_valid", "", [](const LogSample& s) { return logOf(s).zmpRefValid ? 1.0 : 0.0; });
}

}  // namespace

std::vector<LogColumn> logColumns(const PreparedRun& run, const std::vector<Index>& jointBodies, bool online) {
  const Model& m = run.robot->model;
  Table t;
  stateColumns(t, m);
  sensorColumns(t, m);
  sceneAndJointColumns(t, m, run.scenario, jointBodies);
  if (online) onlineColumns(t, m, jointBodies);
  return std::move(t.cols);
}

Recorder::Recorder(Simulation& sim, const std::string& path)
    : m_(sim.run().robot->model), plant_(sim.cosim().plant()),
      columns_(logColumns(sim.run(), sim.cosim().jointBodies(), sim.online() != nullptr)),
      buffer_(std::size_t{1} << 20), file_(std::fopen(path.c_str(), "w")), path_(path) {
  if (!file_) throw RuntimeError(path + ": cannot be written");
  std::setvbuf(file_.get(), buffer_.data(), _IOFBF, buffer_.size());
  for (std::size_t i = 0; i < columns_.size(); ++i) std::fprintf(file_.get(), "%s%s", i ? "," : "", columns_[i].header().c_str());
  std::fprintf(file_.get(), "\n");
  const std::size_t np = sim.run().scenario.scene.pendulums.size();
  sample_.pendulumX.assign(np, Vec3::Zero());
  sample_.pendulumV.assign(np, Vec3::Zero());
}

void Recorder::frame(const Frame& f) {
  if (!file_) throw std::logic_error("Recorder::frame: the log " + path_ + " is closed");
  sample_.frame = &f;
  sample_.zmp = trueZmp(m_, f.data, f.contacts);
  sample_.forceSensors = &plant_.forceSensorWrenches();
  sample_.imus = &plant_.imus();
  sample_.disturbance = plant_.disturbanceForce();
  for (std::size_t k = 0; k < sample_.pendulumX.size(); ++k) {
    sample_.pendulumX[k] = plant_.pendulumPosition(k);
    sample_.pendulumV[k] = plant_.pendulumVelocity(k);
  }
  // One row in one write, what printf's %.6f and %.9g give without the locale: std::to_chars for the
  // time, formatG9 (a twentieth of a step faster, number_format.hpp) for the rest.
  row_.resize(columns_.size() * 32 + 2);
  char* p = row_.data();
  char* const end = row_.data() + row_.size();
  for (std::size_t i = 0; i < columns_.size(); ++i) {
    if (i) *p++ = ',';
    const double v = columns_[i].get(sample_);
    p = i ? formatG9(p, end, v) : std::to_chars(p, end, v, std::chars_format::fixed, 6).ptr;
  }
  *p++ = '\n';
  sample_.frame = nullptr;  // the frame lives for this call only
  const auto n = static_cast<std::size_t>(p - row_.data());
  if (std::fwrite(row_.data(), 1, n, file_.get()) != n) {
    const int error = errno;  // before anything else can set it
    throw RuntimeError(path_ + ": writing the log failed (" + std::strerror(error) + ")");
  }
}

void Recorder::close() {
  std::FILE* f = file_.release();
  if (!f) return;
  int error = 0;
  if (std::fflush(f) != 0) error = errno;
  else if (std::ferror(f)) error = EIO;  // an earlier write failed
  if (std::fclose(f) != 0 && error == 0) error = errno;
  if (error != 0) throw RuntimeError(path_ + ": writing the log failed (" + std::strerror(error) + ")");
}

void writeRunInputs(const std::string& dir, const PreparedRun& run) {
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/scenario.yaml";
  std::ofstream out(path);
  out << resolvedScenarioYaml(run.scenario);
  out.close();
  if (!out) throw RuntimeError(path + ": cannot be written");
  if (run.planned) writePlanCsv(run.robot->model, run.plan, dir + "/plan.csv", "the plan of " + run.scenario.path);
}

}  // namespace dmc::sim

namespace dmc::sim {

void writeSummaryJson(const std::string& path, const PreparedRun& run, const RunSummary& r) {
  const Model& model = run.robot->model;
  std::ofstream js(path);
  config::JsonWriter w(js);
  w.beginObject(true).member("real_time_factor", r.realTimeFactor).member("duration_s", r.duration).member("fell", r.fell);
  w.member("seed", run.scenario.seed);
  w.key("robot").beginObject().member("name", model.name).member("mass_kg", model.totalMass()).end();
  w.member("frames_rejected", r.framesRejected).member("firmware_faults", r.faults);
  w.key("faulted_joints").beginObject();
  for (const auto& [joint, faults] : r.faultedJoints) w.member(joint, faults);
  w.end().key("contacts").beginObject(true);
  for (const auto& [contact, fz] : r.meanFz) w.key(contact).beginObject().member("mean_fz_N", fz).end();
  w.end();
  if (!run.scenario.scene.pendulums.empty()) {
    w.key("force_sensors").beginObject(true);
    for (const SensorPeak& p : r.forceSensorPeaks)
      w.key(p.sensor).beginObject().member("peak_fz_N", p.fz).member("peak_force_N", p.force).end();
    w.end();
  }
  if (run.planned || run.scenario.controller.mode == DMC_FW_MODE_CURRENT_TORQUE) {  // the online system's
    w.key("estimation").beginObject().member("thigh_fz_rms_N", r.estimationThighFzRms);
    w.member("landing_thigh_fz_rms_N", r.landingThighFzRms).member("landing_samples", r.landingSamples).end();
    w.key("zmp").beginObject().member("tracking_rms_m", r.zmpTrackingRms).end();
  }
  if (r.online.periods > 0) {  // the whole-body layer's refusals and fallbacks (sim/metrics.hpp OnlineHealth)
    const OnlineHealth& h = r.online;
    w.key("online").beginObject().member("periods", h.periods);
    long long mustBeZero = 0;  // the healthy run's zero counters' sum: the one figure the experiments check
    for (const OnlineHealth::Counter& c : h.counters()) {
      w.member(c.name, c.value);
      if (c.mustBeZero) mustBeZero += c.value;
    }
    w.member("must_be_zero_total", mustBeZero).end();
  }
  w.key("motion").beginObject().member("hand_slip_m", r.handSlip).member("hand_slip_contact", r.handSlipContact);
  w.member("peak_contact_force_N", r.peakContactForce).member("peak_contact_force_contact", r.peakContactForceContact);
  w.member("torque_limited_fraction", r.torqueLimitedFraction).member("velocity_ratio_max", r.velocityRatioMax);
  w.member("effort", r.effort).end();
  if (run.planned) {
    w.key("plan").beginObject().member("duration_s", run.plan.duration()).member("planned_root_dy_m", r.plannedRootDy);
    w.member("achieved_root_dy_m", r.achievedRootDy).member("achieved_root_dx_m", r.achievedRootDx);
    w.member("torque_ratio_max", run.planReport.torqueRatioMax).member("torque_ratio_joint", run.planReport.torqueRatioJoint);
    w.member("distribution_not_optimal_samples", run.planReport.distributionNotOptimal).end();
  }
  w.end();
  if (!js) throw RuntimeError(path + ": cannot be written");
}

}  // namespace dmc::sim
