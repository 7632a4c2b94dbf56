#include "run.hpp"

#include "posture.hpp"
#include "posture_hold.hpp"

#include <dmc/urdf.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>

namespace dmc::sim {
namespace {

struct FileCloser {
  void operator()(std::FILE* f) const { if (f) std::fclose(f); }
};

}  // namespace

RunSummary runScenario(const Scenario& s, const std::string& outDir, bool progress) {
  const Model model = urdf::loadRobot(s.robot);
  const std::string urdfPath = urdf::resolveUrdfPath(s.robot);
  Cosim cs(model, urdfPath, s.scene, s.cosim);
  const VecX q0 = sittingConfiguration(model, s.scene.table);
  cs.reset(q0, VecX::Zero(model.nv));
  PostureHold wb(model, q0, s.controller);

  std::filesystem::create_directories(outDir);
  std::ofstream(outDir + "/scenario.yaml") << resolvedScenarioYaml(s);
  std::unique_ptr<std::FILE, FileCloser> log(std::fopen((outDir + "/log.csv").c_str(), "w"));
  if (!log) throw std::runtime_error(outDir + "/log.csv: cannot be written");
  std::fprintf(log.get(), "t_s,root_x_m,root_y_m,root_z_m,root_qx,root_qy,root_qz,root_qw");
  for (const auto& c : model.contacts) std::fprintf(log.get(), ",%s_fz_true_N", c.name.c_str());
  std::fprintf(log.get(), ",other_fz_true_N");
  for (Index b = 1; b < model.nbodies; ++b) std::fprintf(log.get(), ",%s_q_rad", model.jointNames[b].c_str());
  for (Index b = 1; b < model.nbodies; ++b) std::fprintf(log.get(), ",%s_tau_Nm", model.jointNames[b].c_str());
  std::fprintf(log.get(), "\n");

  RunSummary r;
  r.duration = s.duration;
  std::vector<double> fzSum(model.contacts.size(), 0.0);
  long samples = 0;
  const int stepsPerFrame = std::max(1, s.cosim.ticksPerFrame / s.cosim.ticksPerMechanicalStep);
  const long steps = static_cast<long>(std::llround(s.duration * s.cosim.tickRate / s.cosim.ticksPerMechanicalStep));
  VecX q, v;
  int shown = -1;
  const auto start = std::chrono::steady_clock::now();
  for (long k = 0; k < steps; ++k) {
    cs.step(wb);
    if ((k + 1) % stepsPerFrame != 0 && k + 1 != steps) continue;
    cs.plant().getState(q, v);
    const auto& truth = cs.plant().contacts();
    std::fprintf(log.get(), "%.6f", cs.time());
    for (int i = 0; i < 7; ++i) std::fprintf(log.get(), ",%.9g", q[i]);
    for (std::size_t c = 0; c < truth.size(); ++c) {
      std::fprintf(log.get(), ",%.6g", truth[c].force.z());
      if (c < fzSum.size()) fzSum[c] += truth[c].force.z();
    }
    for (Index b = 1; b < model.nbodies; ++b) std::fprintf(log.get(), ",%.9g", q[model.idxQ[b]]);
    for (int j = 0; j < cs.appliedTorques().size(); ++j) std::fprintf(log.get(), ",%.6g", cs.appliedTorques()[j]);
    std::fprintf(log.get(), "\n");
    ++samples;
    // Fell: the pelvis dropped 15 cm or tilted more than 45 degrees.
    const Quat Q(q[6], q[3], q[4], q[5]);
    if (q[2] < q0[2] - 0.15 || (Q.normalized().toRotationMatrix().col(2).z() < std::cos(M_PI / 4))) r.fell = true;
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
  r.realTimeFactor = wall > 0 ? s.duration / wall : 0.0;
  for (std::size_t c = 0; c < fzSum.size(); ++c) r.meanFz.emplace_back(model.contacts[c].name, fzSum[c] / std::max(1L, samples));
  r.framesRejected = cs.framesRejected();
  for (std::size_t j = 0; j < cs.firmware().size(); ++j) {
    const unsigned f = cs.firmware()[j].faults;
    r.faults |= f;
    if (f) r.faultedJoints.emplace_back(model.jointNames[cs.jointBodies()[j]], f);
  }

  std::ofstream js(outDir + "/summary.json");
  js.precision(9);
  js << "{\n  \"real_time_factor\": " << r.realTimeFactor << ",\n  \"duration_s\": " << r.duration
     << ",\n  \"fell\": " << (r.fell ? "true" : "false") << ",\n  \"seed\": " << s.seed
     << ",\n  \"frames_rejected\": " << r.framesRejected << ",\n  \"firmware_faults\": " << r.faults
     << ",\n  \"faulted_joints\": {";
  for (std::size_t j = 0; j < r.faultedJoints.size(); ++j)
    js << (j ? ", " : "") << "\"" << r.faultedJoints[j].first << "\": " << r.faultedJoints[j].second;
  js << "},\n  \"contacts\": {";
  for (std::size_t c = 0; c < r.meanFz.size(); ++c)
    js << (c ? "," : "") << "\n    \"" << r.meanFz[c].first << "\": {\"mean_fz_N\": " << r.meanFz[c].second << "}";
  js << "\n  }\n}\n";
  return r;
}

}  // namespace dmc::sim
