#pragma once

#include <dmc/dmc.hpp>
#include <dmc/urdf.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>

#include <unistd.h>

namespace dmc::test {

inline std::string sourcePath(const std::string& rel) { return std::string(DMC_SOURCE_DIR) + "/" + rel; }
/// A whole file's bytes ("" when it cannot be read).
inline std::string readAll(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}
inline std::string dmcJaxonSide() { return sourcePath("robots/dmc_jaxon/robot.yaml"); }
inline std::string dmcJaxonUrdf() { return sourcePath("robots/dmc_jaxon/dmc_jaxon.urdf"); }
/// The third-party JAXON, beside the repository when the workplace provides it.
inline std::string jaxonUrdf() { return sourcePath("../shared/models/jaxon/jaxon_jvrc.urdf"); }
inline std::string jaxonSide() { return sourcePath("robots/jaxon_jvrc/robot.yaml"); }
/// The project's robot, loaded once per test binary.
inline const Model& dmcJaxon() {
  static const Model m = urdf::loadRobot(dmcJaxonSide());
  return m;
}
inline bool haveJaxon() { return std::filesystem::exists(jaxonUrdf()); }
/// The third-party TALOS (../shared/models/talos/), beside the repository when the workplace provides it.
inline std::string talosUrdf() { return sourcePath("../shared/models/talos/robots/talos_reduced.urdf"); }
inline std::string talosSide() { return sourcePath("robots/talos/robot.yaml"); }
inline bool haveTalos() { return std::filesystem::exists(talosUrdf()); }

namespace detail {
/// This process's folder under the system's temporary directory: a fresh name (ctest runs the tests of one
/// binary as parallel processes, and a stale folder of an earlier process may be there), removed at exit
/// unless DMC_KEEP_TEST_OUTPUT is set (to look at a failed run's files).
class ScratchRoot {
 public:
  ScratchRoot() {
    const std::filesystem::path tmp = std::filesystem::temp_directory_path();
    for (unsigned k = 0;; ++k) {
      path_ = tmp / ("dmc-test-" + std::to_string(::getpid()) + "-" + std::to_string(k));
      if (std::filesystem::create_directory(path_)) return;  // false: it exists, try the next name
    }
  }
  ~ScratchRoot() {
    std::error_code ec;
    if (!std::getenv("DMC_KEEP_TEST_OUTPUT")) std::filesystem::remove_all(path_, ec);
  }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};
}  // namespace detail

/// An empty folder for one test's output files, never inside the source tree: `name` under this process's
/// temporary folder (emptied if an earlier call made it).
inline std::string scratchDir(const std::string& name) {
  static const detail::ScratchRoot root;
  const std::filesystem::path dir = root.path() / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

#define DMC_REQUIRE_JAXON()                                                                  \
  do {                                                                                       \
    if (!::dmc::test::haveJaxon()) GTEST_SKIP() << "no " << ::dmc::test::jaxonUrdf();       \
  } while (0)

#define DMC_REQUIRE_TALOS()                                                                  \
  do {                                                                                       \
    if (!::dmc::test::haveTalos()) GTEST_SKIP() << "no " << ::dmc::test::talosUrdf();        \
  } while (0)

/// Raises `worst` to `e`, keeping a NaN once seen: std::max(worst, NaN) returns worst, so a NaN error would
/// leave the running worst at its start and pass any EXPECT_LT on it. With this a NaN fails the check.
inline void keepWorst(double& worst, double e) {
  if (!std::isnan(worst) && !(e <= worst)) worst = e;
}

inline VecX randomVector(int n, std::mt19937_64& rng, double scale = 1.0) {
  std::normal_distribution<double> d(0.0, scale);
  VecX v(n);
  for (int i = 0; i < n; ++i) v[i] = d(rng);
  return v;
}

}  // namespace dmc::test
