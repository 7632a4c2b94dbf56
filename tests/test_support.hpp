#pragma once

#include <dmc/dmc.hpp>
#include <dmc/urdf.hpp>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>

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

#define DMC_REQUIRE_JAXON()                                                                  \
  do {                                                                                       \
    if (!::dmc::test::haveJaxon()) GTEST_SKIP() << "no " << ::dmc::test::jaxonUrdf();       \
  } while (0)

inline VecX randomVector(int n, std::mt19937_64& rng, double scale = 1.0) {
  std::normal_distribution<double> d(0.0, scale);
  VecX v(n);
  for (int i = 0; i < n; ++i) v[i] = d(rng);
  return v;
}

}  // namespace dmc::test
