// Scratch side files beside tests/data/tiny_arm.urdf (the URDF the tiny arm's side files name).
#pragma once

#include "test_support.hpp"

#include <filesystem>
#include <fstream>
#include <string>

namespace dmc::test {

/// `text` as `name` in the folder `dir` (a scratchDir the caller keeps: scratchDir empties it), which also
/// gets a copy of tiny_arm.urdf.
inline std::string writeBesideTinyArm(const std::string& dir, const std::string& name, const std::string& text) {
  std::filesystem::copy_file(sourcePath("tests/data/tiny_arm.urdf"), dir + "/tiny_arm.urdf",
                             std::filesystem::copy_options::overwrite_existing);
  const std::string p = dir + "/" + name;
  std::ofstream(p) << text;
  return p;
}

}  // namespace dmc::test
