// Reading a run folder for the replay page: the resolved scenario, its robot, and the frames of log.csv the
// page needs (decimated), every problem an error naming the file.
#include "replay.hpp"

#include <dmc/errors.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

namespace dmc::sim {
namespace {

std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw RuntimeError(path + ": cannot be read (is this a dmc-cosim run folder?)");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// log.csv split into its header's names and the spans of its rows (no copy of the text).
struct CsvLines {
  std::vector<std::string> header;
  std::vector<std::pair<const char*, const char*>> rows;
};

CsvLines splitCsv(const std::string& text, const std::string& path) {
  CsvLines c;
  const char* p = text.data();
  const char* end = p + text.size();
  const char* nl = static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)));
  if (!nl) throw RuntimeError(path + ": no header line (an empty or truncated log)");
  std::stringstream hs(std::string(p, nl));
  for (std::string name; std::getline(hs, name, ',');) c.header.push_back(name);
  for (p = nl + 1; p < end; p = nl + 1) {
    nl = static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)));
    // The recorder ends every row with a newline: a last row without one was cut off mid-write.
    if (!nl)
      throw RuntimeError(path + ": line " + std::to_string(c.rows.size() + 2) +
                         " is cut short (no end of line): a truncated log; re-run the scenario");
    const auto fields = static_cast<std::size_t>(std::count(p, nl, ',')) + 1;
    if (fields != c.header.size())
      throw RuntimeError(path + ": line " + std::to_string(c.rows.size() + 2) + " has " + std::to_string(fields) +
                         " fields, the header " + std::to_string(c.header.size()) + " (a truncated or damaged log)");
    c.rows.emplace_back(p, nl);
  }
  if (c.rows.empty()) throw RuntimeError(path + ": no frame after the header (the run wrote nothing)");
  return c;
}

bool endsWith(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

/// The robot's joint columns must be the log's: a log of another robot (or of another version of this
/// one) would pose the wrong links.
void checkJoints(const Model& m, const std::vector<std::string>& header, const std::string& path, const std::string& side) {
  const std::string tail = "_q_true_rad";
  std::set<std::string> logged;
  for (const std::string& h : header)
    if (endsWith(h, tail)) logged.insert(h.substr(0, h.size() - tail.size()));
  std::set<std::string> robot;
  for (Index b : m.actuated) robot.insert(m.jointNames[b]);
  if (logged == robot) return;
  std::string missing, extra;
  for (const std::string& j : robot)
    if (!logged.count(j)) missing += (missing.empty() ? "" : ", ") + j;
  for (const std::string& j : logged)
    if (!robot.count(j)) extra += (extra.empty() ? "" : ", ") + j;
  throw RuntimeError(path + ": not a log of robot '" + m.name + "' (" + side + ")" +
                     (missing.empty() ? "" : ": no column for its joints " + missing) +
                     (extra.empty() ? "" : ": columns for joints it does not have: " + extra));
}

/// The columns the page reads, in its order; `required` ones must be in the log, the others (the online
/// system's, the used tangential force) are kept when present.
std::vector<std::string> pageColumns(const ReplayRun& r, const std::vector<std::string>& header, const std::string& path) {
  const Model& m = r.robot->model;
  std::vector<std::string> required{"t_s"}, optional;
  for (const char* c : {"x", "y", "z"}) required.push_back(std::string("root_") + c + "_m");
  for (const char* c : {"qx", "qy", "qz", "qw"}) required.push_back(std::string("root_") + c);
  for (Index b : m.actuated) required.push_back(m.jointNames[b] + "_q_true_rad");
  for (const ContactSurface& c : m.contacts) {
    for (const char* a : {"x", "y", "z"}) {
      required.push_back(c.name + "_f" + a + "_true_N");
      optional.push_back(c.name + "_f" + a + "_est_N");
    }
    optional.push_back(c.name + "_in_contact_plan");
  }
  for (const char* a : {"x", "y", "z"}) {
    required.push_back(std::string("zmp_") + a + "_true_m");
    required.push_back(std::string("disturbance_f") + a + "_N");
    optional.push_back(std::string("zmp_meas_") + a + "_m");
    optional.push_back(std::string("zmp_mod_") + a + "_m");
    for (const PendulumParams& p : r.scenario.scene.pendulums) required.push_back(p.name + "_" + a + "_m");
  }
  optional.push_back("zmp_meas_valid");
  const std::set<std::string> have(header.begin(), header.end());
  for (const std::string& c : required)
    if (!have.count(c)) throw RuntimeError(path + ": no column '" + c + "' (not a dmc-cosim log of this scenario?)");
  for (const std::string& c : optional)
    if (have.count(c)) required.push_back(c);
  return required;
}

/// "PATH: line N, column 'C': WHAT", the error of one field of the log.
RuntimeError fieldError(const std::string& path, std::size_t line, const std::string& column, const char* what) {
  return RuntimeError(path + ": line " + std::to_string(line) + ", column '" + column + "': " + what);
}

/// A field of a log row as a number: the whole field must parse (a NaN or infinity does); `line` and `column`
/// name it in the error.
double field(const char* p, const char* end, const std::string& path, std::size_t line, const std::string& column) {
  char* stop = nullptr;
  const double v = std::strtod(p, &stop);
  const char* fieldEnd = static_cast<const char*>(std::memchr(p, ',', static_cast<std::size_t>(end - p)));
  if (stop == p || stop != (fieldEnd ? fieldEnd : end)) throw fieldError(path, line, column, "not a number");
  return v;
}

/// The rows kept: every `stride`-th, the last, and the one nearest each snapshot instant. The time column
/// must be finite and increase on every row (a log's rows are its frames in order).
std::vector<std::size_t> keptRows(const CsvLines& c, const ReplayOptions& o, const std::string& path) {
  std::vector<double> t(c.rows.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    t[i] = field(c.rows[i].first, c.rows[i].second, path, i + 2, "t_s");
    if (!std::isfinite(t[i])) throw fieldError(path, i + 2, "t_s", "not finite");
    if (i > 0 && !(t[i] > t[i - 1]))
      throw RuntimeError(path + ": line " + std::to_string(i + 2) + ": the time column does not increase");
  }
  const double dt = t.size() > 1 ? (t.back() - t.front()) / static_cast<double>(t.size() - 1) : 1.0;
  // In double, then bounded: a tiny step or frame rate gives a stride beyond any size_t.
  const double every = std::floor(1.0 / (dt * o.minFps) + 1e-9);
  const auto stride = static_cast<std::size_t>(std::clamp(every, 1.0, static_cast<double>(std::max<std::size_t>(t.size(), 1))));
  std::set<std::size_t> keep;
  for (std::size_t i = 0; i < t.size(); i += stride) keep.insert(i);
  keep.insert(t.size() - 1);
  for (double s : o.snapshots) {
    const auto it = std::lower_bound(t.begin(), t.end(), s);
    std::size_t i = static_cast<std::size_t>(it - t.begin());
    if (i == t.size() || (i > 0 && s - t[i - 1] < t[i] - s)) --i;
    keep.insert(i);
  }
  return {keep.begin(), keep.end()};
}

void readLog(ReplayRun& r, const std::string& path, const ReplayOptions& o) {
  const std::string text = readText(path);
  const CsvLines c = splitCsv(text, path);
  checkJoints(r.robot->model, c.header, path, r.robot->sideFile);
  r.channels = pageColumns(r, c.header, path);
  // The pose (time, root, joints: pageColumns' first channels) must be finite; estimates may be NaN.
  const std::size_t posed = 8 + r.robot->model.actuated.size();
  // Field index in the row -> channel (or none): the rows are walked once, left to right.
  std::vector<int> channelOf(c.header.size(), -1);
  for (std::size_t k = 0; k < r.channels.size(); ++k)
    channelOf[static_cast<std::size_t>(std::find(c.header.begin(), c.header.end(), r.channels[k]) - c.header.begin())] =
        static_cast<int>(k);
  const std::vector<std::size_t> rows = keptRows(c, o, path);
  r.logRows = c.rows.size();
  r.frames = rows.size();
  r.data.assign(r.frames * r.channels.size(), 0.0f);
  for (std::size_t f = 0; f < rows.size(); ++f) {
    const char *p = c.rows[rows[f]].first, *end = c.rows[rows[f]].second;
    for (std::size_t i = 0; i < channelOf.size(); ++i) {
      const int k = channelOf[i];
      if (k >= 0) {
        const double v = field(p, end, path, rows[f] + 2, c.header[i]);
        if (static_cast<std::size_t>(k) < posed && !std::isfinite(v)) throw fieldError(path, rows[f] + 2, c.header[i], "not finite");
        r.data[f * r.channels.size() + static_cast<std::size_t>(k)] = static_cast<float>(v);
      }
      p = static_cast<const char*>(std::memchr(p, ',', static_cast<std::size_t>(end - p)));
      if (!p) break;
      ++p;
    }
  }
}

/// The scenario's name, from the resolved file's first line ("# resolved from <original path>"), with the
/// run folder's name when they differ (experiment scripts write many runs of one scenario).
std::string scenarioName(const std::string& resolved) {
  std::ifstream in(resolved);
  std::string first;
  std::getline(in, first);
  const std::string mark = "# resolved from ";
  const std::filesystem::path folder = std::filesystem::absolute(resolved).parent_path();
  if (first.rfind(mark, 0) != 0) return folder.filename().string();
  const std::string stem = std::filesystem::path(first.substr(mark.size())).stem().string();
  return stem == folder.filename().string() ? stem : stem + " (" + folder.filename().string() + ")";
}

}  // namespace

ReplayRun readReplayRun(const std::string& dir, const ReplayOptions& options) {
  ReplayRun r;
  r.dir = dir;
  const std::string log = (std::filesystem::path(dir) / "log.csv").string();
  const std::string scenario = (std::filesystem::path(dir) / "scenario.yaml").string();
  // The log is checked first: a folder without one is the commonest mistake (a run without a log).
  if (!std::filesystem::exists(log)) throw RuntimeError(log + ": no such file (is this a dmc-cosim run folder?)");
  if (!std::filesystem::exists(scenario)) throw RuntimeError(scenario + ": no such file (is this a dmc-cosim run folder?)");
  r.scenario = loadScenario(scenario);
  r.robot = Robot::load(r.scenario.robot);
  r.label = scenarioName(scenario);
  readLog(r, log, options);
  return r;
}

}  // namespace dmc::sim
