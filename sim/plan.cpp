#include "plan.hpp"

#include <dmc/errors.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace dmc::sim {
namespace {

const char* kRootQ[] = {"root_x_m", "root_y_m", "root_z_m", "root_qx", "root_qy", "root_qz", "root_qw"};
const char* kRootV[] = {"root_vx_local_mps", "root_vy_local_mps", "root_vz_local_mps",
                        "root_wx_local_radps", "root_wy_local_radps", "root_wz_local_radps"};
const char* kRootA[] = {"root_ax_local_mps2", "root_ay_local_mps2", "root_az_local_mps2",
                        "root_dwx_local_radps2", "root_dwy_local_radps2", "root_dwz_local_radps2"};
const char* kWrench[] = {"_fx_N", "_fy_N", "_fz_N", "_nx_Nm", "_ny_Nm", "_nz_Nm"};

}  // namespace

std::vector<std::string> planColumns(const Model& m) {
  std::vector<std::string> c{"t_s"};
  const std::vector<Index>& js = m.actuated;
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
  if (!f) throw RuntimeError(path + ": cannot be written");
  std::fprintf(f, "# dmc plan, format 1: %zu samples every %.9g s", plan.samples.size(), plan.dt);
  if (!comment.empty()) std::fprintf(f, "; %s", comment.c_str());
  std::fprintf(f, "\n");
  const auto cols = planColumns(m);
  for (std::size_t i = 0; i < cols.size(); ++i) std::fprintf(f, "%s%s", i ? "," : "", cols[i].c_str());
  std::fprintf(f, "\n");
  const std::vector<Index>& js = m.actuated;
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
  if (std::fclose(f) != 0) throw RuntimeError(path + ": write error");
}

namespace {

// Reading a plan file: the header row, the columns against the model's, then one sample per row; every
// error names the file and the line (and the column where there is one).
class PlanCsvReader {
 public:
  PlanCsvReader(const Model& m, const std::string& path) : m_(m), path_(path), in_(path), js_(m.actuated) {
    if (!in_) throw ConfigError(path + ": cannot be opened");
  }

  PlanTrajectory read() {
    readHeader();
    PlanTrajectory plan;
    plan.floatingBase = m_.hasFreeFlyer();
    std::vector<double> row(head_.size()), times;
    std::string line;
    while (nextLine(line)) {
      parseRow(line, row);
      times.push_back(row[static_cast<std::size_t>(at_[0])]);
      plan.samples.push_back(sample(row));
    }
    if (plan.samples.size() < 2) throw ConfigError(path_ + ": a plan needs at least two samples");
    plan.dt = uniformStep(times);
    return plan;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw ConfigError(path_ + ": line " + std::to_string(lineNo_) + ": " + what);
  }
  /// The next line that is not empty or a comment (CRLF files too).
  bool nextLine(std::string& line) {
    while (std::getline(in_, line)) {
      ++lineNo_;
      if (!line.empty() && line.back() == '\r') line.pop_back();
      if (!line.empty() && line[0] != '#') return true;
    }
    return false;
  }
  /// The header row, and the file column of each of the model's columns.
  void readHeader() {
    std::string line;
    if (nextLine(line))
      for (std::stringstream ss(line); std::getline(ss, line, ',');) head_.push_back(line);
    if (head_.empty()) throw ConfigError(path_ + ": no header row");
    const auto cols = planColumns(m_);
    at_.assign(cols.size(), -1);
    for (std::size_t i = 0; i < head_.size(); ++i) {
      bool known = false;
      for (std::size_t c = 0; c < cols.size(); ++c)
        if (cols[c] == head_[i]) {
          if (at_[c] >= 0) fail("column '" + head_[i] + "' appears twice");
          at_[c] = static_cast<int>(i);
          known = true;
        }
      if (!known) fail("unknown column '" + head_[i] + "' for this robot");
    }
    for (std::size_t c = 0; c < cols.size(); ++c)
      if (at_[c] < 0) fail("column '" + cols[c] + "' is missing");
  }
  /// One row's numbers, in file order.
  void parseRow(const std::string& text, std::vector<double>& row) const {
    std::size_t n = 0;
    std::string cell;
    for (std::stringstream ss(text); std::getline(ss, cell, ',');) {
      if (n >= row.size()) fail("more values than columns");
      char* end = nullptr;
      const double x = std::strtod(cell.c_str(), &end);
      if (cell.empty() || *end != '\0' || !std::isfinite(x))
        fail("column '" + head_[n] + "': '" + cell + "' is not a finite number");
      row[n++] = x;
    }
    if (n != row.size()) fail(std::to_string(n) + " values for " + std::to_string(row.size()) + " columns");
  }
  /// The sample of a row (its columns in planColumns order, after t_s).
  PlanSample sample(const std::vector<double>& row) const {
    std::size_t c = 1;
    auto next = [&]() { return row[static_cast<std::size_t>(at_[c++])]; };
    const bool ff = m_.hasFreeFlyer();
    PlanSample s;
    s.q = VecX::Zero(m_.nq);
    s.v = VecX::Zero(m_.nv);
    s.a = VecX::Zero(m_.nv);
    s.tau = VecX::Zero(static_cast<Eigen::Index>(js_.size()));
    if (ff) for (int i = 0; i < 7; ++i) s.q[i] = next();
    for (Index b : js_) s.q[m_.idxQ[b]] = next();
    if (ff) for (int i = 0; i < 6; ++i) s.v[i] = next();
    for (Index b : js_) s.v[m_.idxV[b]] = next();
    if (ff) for (int i = 0; i < 6; ++i) s.a[i] = next();
    for (Index b : js_) s.a[m_.idxV[b]] = next();
    for (std::size_t j = 0; j < js_.size(); ++j) s.tau[static_cast<Eigen::Index>(j)] = next();
    s.contacts.resize(m_.contacts.size());
    for (std::size_t k = 0; k < m_.contacts.size(); ++k) {
      const double flag = next();
      if (flag != 0.0 && flag != 1.0) fail(m_.contacts[k].name + "_in_contact must be 0 or 1");
      s.contacts[k].inContact = flag == 1.0;
      for (int i = 0; i < 6; ++i) s.contacts[k].wrench[i] = next();
      s.contacts[k].fzMax = next();
      // A negative limit has no meaning and OnlineSystem refuses the sample (parseRow has the finiteness).
      if (s.contacts[k].fzMax < 0)
        fail("column '" + m_.contacts[k].name + "_fzmax_N': " + std::to_string(s.contacts[k].fzMax) +
             " N is negative (a contact's f_max must be >= 0)");
    }
    if (ff && std::abs(s.q.segment<4>(3).norm() - 1.0) > 1e-6) fail("the root quaternion is not unit length");
    return s;
  }
  /// The samples' uniform time step.
  double uniformStep(const std::vector<double>& times) const {
    const double dt = (times.back() - times.front()) / static_cast<double>(times.size() - 1);
    if (!(dt > 0) || std::abs(times[0]) > 1e-9) throw ConfigError(path_ + ": t_s must start at 0 and increase");
    for (std::size_t k = 1; k < times.size(); ++k)
      if (std::abs(times[k] - dt * static_cast<double>(k)) > 1e-6 * dt + 1e-12 * std::abs(times[k]))
        throw ConfigError(path_ + ": sample " + std::to_string(k) + " (t_s " + std::to_string(times[k]) +
                          "): samples must be uniformly spaced by " + std::to_string(dt) + " s");
    return dt;
  }

  const Model& m_;
  const std::string& path_;
  std::ifstream in_;
  std::vector<Index> js_;
  int lineNo_ = 0;
  std::vector<std::string> head_;
  std::vector<int> at_;  // file column of each expected column
};

}  // namespace

PlanTrajectory readPlanCsv(const Model& m, const std::string& path) { return PlanCsvReader(m, path).read(); }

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
