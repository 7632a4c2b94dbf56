#include "plan.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace dmc::sim {
namespace {

std::vector<Index> joints(const Model& m) {
  std::vector<Index> j;
  for (Index b = 1; b < m.nbodies; ++b)
    if (m.jointNv[b] == 1) j.push_back(b);
  return j;
}

const char* kRootQ[] = {"root_x_m", "root_y_m", "root_z_m", "root_qx", "root_qy", "root_qz", "root_qw"};
const char* kRootV[] = {"root_vx_local_mps", "root_vy_local_mps", "root_vz_local_mps",
                        "root_wx_local_radps", "root_wy_local_radps", "root_wz_local_radps"};
const char* kRootA[] = {"root_ax_local_mps2", "root_ay_local_mps2", "root_az_local_mps2",
                        "root_dwx_local_radps2", "root_dwy_local_radps2", "root_dwz_local_radps2"};
const char* kWrench[] = {"_fx_N", "_fy_N", "_fz_N", "_nx_Nm", "_ny_Nm", "_nz_Nm"};

}  // namespace

std::vector<std::string> planColumns(const Model& m) {
  std::vector<std::string> c{"t_s"};
  const auto js = joints(m);
  const bool ff = m.hasFreeFlyer();
  if (ff) for (const char* n : kRootQ) c.emplace_back(n);
  for (Index b : js) c.push_back(m.jointNames[b] + "_q_rad");
  if (ff) for (const char* n : kRootV) c.emplace_back(n);
  for (Index b : js) c.push_back(m.jointNames[b] + "_dq_radps");
  if (ff) for (const char* n : kRootA) c.emplace_back(n);
  for (Index b : js) c.push_back(m.jointNames[b] + "_ddq_radps2");
  for (Index b : js) c.push_back(m.jointNames[b] + "_tau_Nm");
  for (const auto& k : m.contacts) {
    c.push_back(k.name + "_in_contact");
    for (const char* w : kWrench) c.push_back(k.name + w);
    c.push_back(k.name + "_fzmax_N");
  }
  return c;
}

void writePlanCsv(const Model& m, const PlanTrajectory& plan, const std::string& path, const std::string& comment) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw ModelError(path + ": cannot be written");
  std::fprintf(f, "# dmc plan, format 1: %zu samples every %.9g s", plan.samples.size(), plan.dt);
  if (!comment.empty()) std::fprintf(f, "; %s", comment.c_str());
  std::fprintf(f, "\n");
  const auto cols = planColumns(m);
  for (std::size_t i = 0; i < cols.size(); ++i) std::fprintf(f, "%s%s", i ? "," : "", cols[i].c_str());
  std::fprintf(f, "\n");
  const auto js = joints(m);
  const bool ff = m.hasFreeFlyer();
  for (std::size_t k = 0; k < plan.samples.size(); ++k) {
    const PlanSample& s = plan.samples[k];
    std::fprintf(f, "%.17g", plan.dt * static_cast<double>(k));
    auto put = [&](double x) { std::fprintf(f, ",%.17g", x); };
    if (ff) for (int i = 0; i < 7; ++i) put(s.q[i]);
    for (Index b : js) put(s.q[m.idxQ[b]]);
    if (ff) for (int i = 0; i < 6; ++i) put(s.v[i]);
    for (Index b : js) put(s.v[m.idxV[b]]);
    if (ff) for (int i = 0; i < 6; ++i) put(s.a[i]);
    for (Index b : js) put(s.a[m.idxV[b]]);
    for (std::size_t j = 0; j < js.size(); ++j) put(s.tau.size() ? s.tau[static_cast<Eigen::Index>(j)] : 0.0);
    for (const PlanContact& c : s.contacts) {
      std::fprintf(f, ",%d", c.inContact ? 1 : 0);
      for (int i = 0; i < 6; ++i) put(c.wrench[i]);
      put(c.fzMax);
    }
    std::fprintf(f, "\n");
  }
  if (std::fclose(f) != 0) throw ModelError(path + ": write error");
}

PlanTrajectory readPlanCsv(const Model& m, const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ModelError(path + ": cannot be opened");
  const auto cols = planColumns(m);
  std::string line;
  int lineNo = 0;
  std::vector<std::string> head;
  auto stripCr = [](std::string& l) { if (!l.empty() && l.back() == '\r') l.pop_back(); };  // CRLF files
  while (std::getline(in, line)) {
    ++lineNo;
    stripCr(line);
    if (line.empty() || line[0] == '#') continue;
    for (std::stringstream ss(line); std::getline(ss, line, ',');) head.push_back(line);
    break;
  }
  if (head.empty()) throw ModelError(path + ": no header row");
  std::vector<int> at(cols.size(), -1);  // file column of each expected column
  for (std::size_t i = 0; i < head.size(); ++i) {
    bool known = false;
    for (std::size_t c = 0; c < cols.size(); ++c)
      if (cols[c] == head[i]) {
        if (at[c] >= 0) throw ModelError(path + ": line " + std::to_string(lineNo) + ": column '" + head[i] + "' appears twice");
        at[c] = static_cast<int>(i);
        known = true;
      }
    if (!known) throw ModelError(path + ": line " + std::to_string(lineNo) + ": unknown column '" + head[i] + "' for this robot");
  }
  for (std::size_t c = 0; c < cols.size(); ++c)
    if (at[c] < 0) throw ModelError(path + ": line " + std::to_string(lineNo) + ": column '" + cols[c] + "' is missing");

  PlanTrajectory plan;
  const auto js = joints(m);
  const bool ff = m.hasFreeFlyer();
  plan.floatingBase = ff;
  std::vector<double> row(head.size());
  std::vector<double> times;
  while (std::getline(in, line)) {
    ++lineNo;
    stripCr(line);
    if (line.empty() || line[0] == '#') continue;
    std::size_t n = 0;
    for (std::stringstream ss(line); std::getline(ss, line, ',');) {
      if (n >= row.size()) throw ModelError(path + ": line " + std::to_string(lineNo) + ": more values than columns");
      char* end = nullptr;
      const double x = std::strtod(line.c_str(), &end);
      if (line.empty() || *end != '\0' || !std::isfinite(x))
        throw ModelError(path + ": line " + std::to_string(lineNo) + ": column '" + head[n] + "': '" + line +
                         "' is not a finite number");
      row[n++] = x;
    }
    if (n != row.size())
      throw ModelError(path + ": line " + std::to_string(lineNo) + ": " + std::to_string(n) + " values for " +
                       std::to_string(row.size()) + " columns");
    std::size_t c = 0;
    auto next = [&]() { return row[static_cast<std::size_t>(at[c++])]; };
    times.push_back(next());
    PlanSample s;
    s.q = VecX::Zero(m.nq);
    s.v = VecX::Zero(m.nv);
    s.a = VecX::Zero(m.nv);
    s.tau = VecX::Zero(static_cast<Eigen::Index>(js.size()));
    if (ff) for (int i = 0; i < 7; ++i) s.q[i] = next();
    for (Index b : js) s.q[m.idxQ[b]] = next();
    if (ff) for (int i = 0; i < 6; ++i) s.v[i] = next();
    for (Index b : js) s.v[m.idxV[b]] = next();
    if (ff) for (int i = 0; i < 6; ++i) s.a[i] = next();
    for (Index b : js) s.a[m.idxV[b]] = next();
    for (std::size_t j = 0; j < js.size(); ++j) s.tau[static_cast<Eigen::Index>(j)] = next();
    s.contacts.resize(m.contacts.size());
    for (std::size_t k = 0; k < m.contacts.size(); ++k) {
      const double flag = next();
      if (flag != 0.0 && flag != 1.0)
        throw ModelError(path + ": line " + std::to_string(lineNo) + ": " + m.contacts[k].name + "_in_contact must be 0 or 1");
      s.contacts[k].inContact = flag == 1.0;
      for (int i = 0; i < 6; ++i) s.contacts[k].wrench[i] = next();
      s.contacts[k].fzMax = next();
    }
    if (ff && std::abs(s.q.segment<4>(3).norm() - 1.0) > 1e-6)
      throw ModelError(path + ": line " + std::to_string(lineNo) + ": the root quaternion is not unit length");
    plan.samples.push_back(std::move(s));
  }
  if (plan.samples.size() < 2) throw ModelError(path + ": a plan needs at least two samples");
  plan.dt = (times.back() - times.front()) / static_cast<double>(times.size() - 1);
  if (!(plan.dt > 0) || std::abs(times[0]) > 1e-9) throw ModelError(path + ": t_s must start at 0 and increase");
  for (std::size_t k = 1; k < times.size(); ++k)
    if (std::abs(times[k] - plan.dt * static_cast<double>(k)) > 1e-6 * plan.dt + 1e-12 * std::abs(times[k]))
      throw ModelError(path + ": sample " + std::to_string(k) + " (t_s " + std::to_string(times[k]) +
                       "): samples must be uniformly spaced by " + std::to_string(plan.dt) + " s");
  return plan;
}

void PlanTrajectory::sampleAt(double t, PlanSample& out, double contactShift) const {
  const std::size_t n = samples.size();
  if (n < 2) {  // readPlanCsv and planFromKeyframes never make one; a hand-built plan might
    if (n == 1) out = samples[0];
    return;
  }
  const double T = duration();
  const double tc = std::min(std::max(t, 0.0), T);
  std::size_t k = static_cast<std::size_t>(std::floor(tc / dt));
  if (k >= n - 1) k = n - 2;
  const double u = std::min(1.0, std::max(0.0, tc / dt - static_cast<double>(k)));
  const PlanSample& a = samples[k];
  const PlanSample& b = samples[k + 1];
  out.q = (1 - u) * a.q + u * b.q;
  if (floatingBase) {
    Eigen::Vector4d qa = a.q.segment<4>(3), qb = b.q.segment<4>(3);
    if (qa.dot(qb) < 0) qb = -qb;  // the shorter way round
    out.q.segment<4>(3) = ((1 - u) * qa + u * qb).normalized();
  }
  out.v = (1 - u) * a.v + u * b.v;
  out.a = (1 - u) * a.a + u * b.a;
  out.tau = (1 - u) * a.tau + u * b.tau;
  // Contact states of the sample at or before t - shift (the same instant when there is no shift).
  const double ts = std::min(std::max(tc - contactShift, 0.0), T);
  const std::size_t kc = std::min(n - 1, static_cast<std::size_t>(std::floor(ts / dt + 1e-9)));
  for (std::size_t c = 0; c < out.contacts.size(); ++c) {
    out.contacts[c].wrench = (1 - u) * a.contacts[c].wrench + u * b.contacts[c].wrench;
    out.contacts[c].inContact = samples[kc].contacts[c].inContact;
    out.contacts[c].fzMax = samples[kc].contacts[c].fzMax;
    if (contactShift != 0.0) out.contacts[c].wrench = samples[kc].contacts[c].wrench;  // the shifted belief
    if (!out.contacts[c].inContact) out.contacts[c].wrench.setZero();
  }
}

}  // namespace dmc::sim
