// dmc-cosim [SCENARIO] [--out DIR] [--seed N] [--duration S] [--set KEY=VALUE ...] [--no-replay]: run a
// co-simulation scenario.
#include "cli_number.hpp"
#include "replay.hpp"
#include "run.hpp"

#include "../src/config/json.hpp"

#include <algorithm>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <limits>
#include <fstream>
#include <string>
#include <vector>
#include <unistd.h>

namespace {
int usage(std::FILE* out) {
  std::fprintf(out,
               "usage: dmc-cosim [SCENARIO] [--out DIR] [--seed N] [--duration S] [--set KEY=VALUE ...] [--no-replay]\n"
               "Runs a co-simulation scenario (YAML; default: %s) and writes a run folder with log.csv,\n"
               "scenario.yaml (resolved), summary.json and replay.html, the 3-D replay to open in a browser\n"
               "(--no-replay: without it; dmc-replay rebuilds it) (default folder: results/<scenario name>).\n"
               "--set edits the scenario before it is read, e.g. --set bodies.0.release_angle=0.3 or\n"
               "--set controller.friction_compensation=true (list items by index; repeatable).\n",
               DMC_DEFAULT_SCENARIO);
  return out == stdout ? 0 : 2;
}
/// A progress bar on stderr, redrawn when the percentage changes.
class ProgressBar {
 public:
  void operator()(const dmc::sim::RunProgress& p) {
    const int pct = static_cast<int>(100 * p.step / std::max(1L, p.steps));
    if (pct == shown_) return;
    shown_ = pct;
    std::fprintf(stderr, "\r[%-40.*s] %3d%%  t %6.2f s  %.2fx real time", pct * 40 / 100,
                 "########################################", pct, p.simTime, p.wallTime > 0 ? p.simTime / p.wallTime : 0.0);
  }

 private:
  int shown_ = -1;
};

/// replay.html beside the log, and what it cost (replay.json: the README's page size and write time).
void writeReplayPage(const std::string& dir) {
  const dmc::sim::ReplayStats st = dmc::sim::writeReplay({dir}, dir + "/replay.html");
  std::ofstream js(dir + "/replay.json");
  dmc::config::JsonWriter w(js);
  w.beginObject(true).member("page_bytes", st.bytes).member("write_s", st.seconds).member("frames", st.frames).end();
  std::printf("  replay: %s/replay.html (%.2f MB, written in %.2f s)\n", dir.c_str(), st.bytes / 1e6, st.seconds);
}
}  // namespace

int main(int argc, char** argv) {
  std::string scenario = DMC_DEFAULT_SCENARIO, out;
  long long seed = -1;
  double duration = -1;
  std::vector<std::string> sets;
  bool replay = true;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) { std::fprintf(stderr, "dmc-cosim: %s needs a value\n", a.c_str()); std::exit(2); }
      return argv[++i];
    };
    try {
      if (a == "--help" || a == "-h") return usage(stdout);
      else if (a == "--out") out = value();
      else if (a == "--set") sets.push_back(value());
      else if (a == "--no-replay") replay = false;
      else if (a == "--seed") seed = dmc::sim::cli::whole(value(), 0, std::numeric_limits<long long>::max());
      else if (a == "--duration") duration = dmc::sim::cli::number(value(), 1e-9, 1e9);
      else if (!a.empty() && a[0] == '-') { std::fprintf(stderr, "dmc-cosim: unknown option '%s'\n", a.c_str()); return usage(stderr); }
      else scenario = a;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "dmc-cosim: bad value for %s: %s\n", a.c_str(), e.what());
      return 2;
    }
  }
  try {
    dmc::sim::Scenario s = dmc::sim::loadScenario(scenario, sets);
    if (seed >= 0) { s.seed = static_cast<std::uint64_t>(seed); s.cosim.seed = s.seed; }
    if (duration > 0) s.duration = duration;
    if (out.empty()) out = "results/" + std::filesystem::path(scenario).stem().string();
    dmc::sim::RunOptions o;
    o.outDir = out;
    const bool bar = isatty(2) != 0;
    if (bar) o.progress = ProgressBar();
    const auto r = dmc::sim::runScenario(s, o);
    if (bar) std::fprintf(stderr, "\n");
    std::printf("%s: %.2f s simulated, %.2fx real time, %s, %ld frames rejected, firmware faults 0x%x -> %s\n",
                scenario.c_str(), r.duration, r.realTimeFactor, r.fell ? "FELL" : "did not fall", r.framesRejected,
                r.faults, out.c_str());
    for (const auto& [name, fz] : r.meanFz) std::printf("  %-18s mean true fz %8.1f N\n", name.c_str(), fz);
    for (const auto& [joint, f] : r.faultedJoints) std::printf("  fault 0x%x latched on %s\n", f, joint.c_str());
    for (const auto& [name, count] : r.online.mustBeZero())  // a healthy run prints none (summary.json has all)
      if (count != 0) std::printf("  online layer: %s %lld\n", name, count);
    if (replay) writeReplayPage(out);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dmc-cosim: error: %s\n", e.what());
    return 1;
  }
}
