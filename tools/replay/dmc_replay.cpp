// dmc-replay RUN_DIR [RUN_DIR ...] [--out FILE] [--snapshots T[:LABEL],...] [--labels A,B] [--fps N]
//            [--tile WxH]: the replay page of run folders, or a strip of snapshots rendered by headless Chromium.
#include "cli_number.hpp"
#include "replay.hpp"

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>
#include <sys/wait.h>
#include <unistd.h>

namespace {

namespace fs = std::filesystem;

int usage(std::FILE* out) {
  std::fprintf(out,
               "usage: dmc-replay RUN_DIR [RUN_DIR ...] [--out FILE] [--snapshots T[:LABEL],...] [--labels A,B,...]\n"
               "                  [--fps N] [--tile WxH]\n"
               "Writes the replay page of a dmc-cosim run folder (default RUN_DIR/replay.html): the robot, the\n"
               "contact forces, ZMPs and CoM over time, opened from the file system in a browser. Several folders:\n"
               "one page, the robots side by side on one clock (--out needed). --snapshots: the instants side by\n"
               "side; with --out FILE.png rendered to a PNG by headless Chromium (chromium, or $DMC_CHROMIUM).\n");
  return out == stdout ? 0 : 2;
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string item; std::getline(ss, item, sep);)
    if (!item.empty()) out.push_back(item);
  return out;
}

/// "T" or "T:LABEL" per instant.
void parseSnapshots(const std::string& arg, dmc::sim::ReplayOptions& o) {
  for (const std::string& item : split(arg, ',')) {
    const std::size_t colon = item.find(':');
    o.snapshots.push_back(dmc::sim::cli::number(item.substr(0, colon), 0.0, 1e9));
    o.snapshotLabels.push_back(colon == std::string::npos ? "" : item.substr(colon + 1));
  }
}

/// Runs headless Chromium on the snapshot page; its console goes to `log`. Returns its exit status.
int runChromium(const std::string& page, const std::string& png, int width, int height, const std::string& log) {
  const char* env = std::getenv("DMC_CHROMIUM");
  const std::string exe = env && *env ? env : "chromium";
  std::vector<std::string> args{exe, "--headless", "--no-sandbox", "--disable-gpu", "--use-gl=angle",
                                "--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--hide-scrollbars",
                                "--enable-logging=stderr", "--v=0", "--virtual-time-budget=30000",
                                "--window-size=" + std::to_string(width) + "," + std::to_string(height),
                                "--screenshot=" + png, "file://" + fs::absolute(page).string()};
  const pid_t pid = fork();
  if (pid == 0) {
    std::FILE* f = std::fopen(log.c_str(), "w");
    if (f) {
      dup2(fileno(f), 1);
      dup2(fileno(f), 2);
    }
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    execvp(argv[0], argv.data());
    std::fprintf(stderr, "cannot run %s\n", exe.c_str());
    _exit(127);
  }
  int status = 0;
  if (pid < 0 || waitpid(pid, &status, 0) < 0) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// The snapshot strip as a PNG: the page (kept beside the PNG, FILE.png.html) rendered by Chromium, whose
/// console must carry the page's own "snapshots rendered" line (else its error is the message).
void renderPng(const std::vector<std::string>& dirs, const std::string& png, const dmc::sim::ReplayOptions& o) {
  const std::string page = png + ".html", log = png + ".log";
  dmc::sim::writeReplay(dirs, page, o);
  fs::remove(png);
  const int n = static_cast<int>(o.snapshots.size());
  const int rc = runChromium(page, png, n * o.tileWidth, o.tileHeight + 64, log);
  std::ifstream in(log);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string console = ss.str();
  const std::size_t err = console.find("dmc-replay error:");
  if (err != std::string::npos)
    throw std::runtime_error(page + ": " + console.substr(err, console.find('\n', err) - err));
  if (rc != 0 || console.find("dmc-replay: snapshots rendered") == std::string::npos || !fs::exists(png))
    throw std::runtime_error(png + ": headless Chromium did not render " + page + " (exit " + std::to_string(rc) +
                             "; its output: " + log + ")");
  fs::remove(log);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> dirs;
  std::string out;
  dmc::sim::ReplayOptions o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) { std::fprintf(stderr, "dmc-replay: %s needs a value\n", a.c_str()); std::exit(2); }
      return argv[++i];
    };
    try {
      if (a == "--help" || a == "-h") return usage(stdout);
      else if (a == "--out") out = value();
      else if (a == "--snapshots") parseSnapshots(value(), o);
      else if (a == "--labels") o.runLabels = split(value(), ',');
      else if (a == "--fps") o.minFps = dmc::sim::cli::number(value(), 1e-3, 1e4);
      else if (a == "--tile") {
        const std::vector<std::string> wh = split(value(), 'x');
        if (wh.size() != 2) throw std::invalid_argument("tile");
        o.tileWidth = static_cast<int>(dmc::sim::cli::whole(wh[0], 64, 8192));
        o.tileHeight = static_cast<int>(dmc::sim::cli::whole(wh[1], 64, 8192));
      }
      else if (!a.empty() && a[0] == '-') { std::fprintf(stderr, "dmc-replay: unknown option '%s'\n", a.c_str()); return usage(stderr); }
      else dirs.push_back(a);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "dmc-replay: bad value for %s: %s\n", a.c_str(), e.what());
      return 2;
    }
  }
  if (dirs.empty()) return usage(stderr);
  if (!o.runLabels.empty() && o.runLabels.size() != dirs.size()) {  // a label per run folder, in their order
    std::fprintf(stderr, "dmc-replay: --labels gives %zu labels for %zu run folders\n", o.runLabels.size(), dirs.size());
    return 2;
  }
  if (out.empty() && dirs.size() > 1) { std::fprintf(stderr, "dmc-replay: several run folders need --out\n"); return 2; }
  if (out.empty()) out = (fs::path(dirs[0]) / "replay.html").string();
  const bool png = fs::path(out).extension() == ".png";
  if (png && o.snapshots.empty()) { std::fprintf(stderr, "dmc-replay: a PNG needs --snapshots\n"); return 2; }
  try {
    if (png) {
      renderPng(dirs, out, o);
      std::printf("wrote %s (%zu snapshots)\n", out.c_str(), o.snapshots.size());
    } else {
      const dmc::sim::ReplayStats s = dmc::sim::writeReplay(dirs, out, o);
      std::printf("wrote %s (%.2f MB, %zu frames, %.2f s)\n", out.c_str(), s.bytes / 1e6, s.frames, s.seconds);
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dmc-replay: error: %s\n", e.what());
    return 1;
  }
}
