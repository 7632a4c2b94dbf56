// The replay page's robot geometry: STL meshes (binary and ASCII) and the visuals of the robots' URDFs,
// with the fallback (contact spheres, capsules between joints) for bodies the URDF draws nothing on.
#include "test_support.hpp"

#include "replay_visuals.hpp"

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>

using namespace dmc;

namespace {

const std::vector<float> kTriangles{0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 0, 2, 1};

std::string binaryStl(const std::vector<float>& tri) {
  std::string s(80, 's');  // a header that starts with "solid", as many exporters write: the size decides
  const auto n = static_cast<std::uint32_t>(tri.size() / 9);
  s.append(reinterpret_cast<const char*>(&n), 4);
  for (std::uint32_t k = 0; k < n; ++k) {
    s.append(12, '\0');  // the normal
    s.append(reinterpret_cast<const char*>(&tri[9 * k]), 36);
    s.append(2, '\0');
  }
  return s;
}

std::string asciiStl(const std::vector<float>& tri) {
  std::string s = "solid t\n";
  for (std::size_t k = 0; k < tri.size(); k += 9) {
    s += "facet normal 0 0 1\nouter loop\n";
    for (int v = 0; v < 3; ++v)
      s += "vertex " + std::to_string(tri[k + 3 * v]) + " " + std::to_string(tri[k + 3 * v + 1]) + " " +
           std::to_string(tri[k + 3 * v + 2]) + "\n";
    s += "endloop\nendfacet\n";
  }
  return s + "endsolid t\n";
}

std::string write(const std::string& name, const std::string& text) {
  static const std::string dir = test::scratchDir("replay");
  const std::string p = dir + "/" + name;
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

}  // namespace

TEST(ReplayStl, BinaryAndAsciiGiveTheTriangles) {
  EXPECT_EQ(sim::readStl(write("b.stl", binaryStl(kTriangles))), kTriangles);
  EXPECT_EQ(sim::readStl(write("a.stl", asciiStl(kTriangles))), kTriangles);
}

TEST(ReplayStl, UnreadableIsEmptyNotAnError) {
  EXPECT_TRUE(sim::readStl(write("missing_dir_never_written/x.stl", "")).empty());
  EXPECT_TRUE(sim::readStl(write("cut.stl", binaryStl(kTriangles).substr(0, 120))).empty());
  EXPECT_TRUE(sim::readStl(write("bad.stl", "solid x\nvertex 1 2\n")).empty());
}

TEST(ReplayVisuals, DmcJaxonDrawsItsUrdfVisualsOnEveryBody) {
  const auto robot = sim::Robot::load(test::sourcePath("robots/dmc_jaxon/robot.yaml"));
  const std::vector<sim::ReplayVisual> v = sim::robotVisuals(*robot);
  std::set<Index> bodies;
  for (const sim::ReplayVisual& x : v) {
    bodies.insert(x.body);
    // Its URDF draws boxes and cylinders only: a sphere or capsule is the fallback (spheres on leaf bodies).
    EXPECT_TRUE(x.shape == "box" || x.shape == "cylinder")
        << "body " << robot->model.bodyNames[x.body] << " fell back to a " << x.shape << " although its URDF draws it";
  }
  EXPECT_EQ(static_cast<int>(bodies.size()), robot->model.nbodies);
}

TEST(ReplayVisuals, MissingMeshesFallBackToSpheresAndCapsules) {
  if (!std::filesystem::exists(test::jaxonUrdf())) GTEST_SKIP() << "no shared JAXON model";
  // Its meshes (.dae, and absent) cannot be read.
  const auto robot = sim::Robot::load(test::sourcePath("robots/jaxon_jvrc/robot.yaml"));
  const std::vector<sim::ReplayVisual> v = sim::robotVisuals(*robot);
  int spheres = 0, capsules = 0;
  std::set<Index> bodies;
  for (const sim::ReplayVisual& x : v) {
    bodies.insert(x.body);
    spheres += x.shape == "sphere";
    capsules += x.shape == "capsule";
    EXPECT_NE(x.shape, "mesh");
  }
  EXPECT_EQ(static_cast<int>(bodies.size()), robot->model.nbodies);
  EXPECT_GE(spheres, static_cast<int>(robot->model.contactSpheres.size()));
  EXPECT_GT(capsules, 20);
}

// TALOS's visuals are STL meshes behind package:// URIs: they resolve as the loader resolves them (the side
// file's packages: map) and every moving body is drawn from its mesh, none from the fallback.
TEST(ReplayVisuals, TalosDrawsItsStlMeshesThroughThePackageMap) {
  DMC_REQUIRE_TALOS();
  const auto robot = sim::Robot::load(test::talosSide());
  const std::vector<sim::ReplayVisual> v = sim::robotVisuals(*robot);
  int meshes = 0;
  std::set<Index> bodies;
  for (const sim::ReplayVisual& x : v) {
    bodies.insert(x.body);
    if (x.shape != "mesh") continue;
    ++meshes;
    EXPECT_FALSE(x.triangles.empty());
    EXPECT_EQ(x.triangles.size() % 9, 0u);
  }
  EXPECT_EQ(static_cast<int>(bodies.size()), robot->model.nbodies);
  EXPECT_GE(meshes, robot->model.nbodies);
  for (const sim::ReplayVisual& x : v) EXPECT_NE(x.shape, "capsule") << robot->model.bodyNames[x.body];
}
