// A robot as the co-simulation needs it, loaded once and shared by every run that uses it (dmc-plan's
// candidates, the tests): dmc's model and the URDF text the plant builds its Simbody tree from. A run never
// loads a robot itself, nor reads any of its files.
#pragma once

#include "urdf_simbody.hpp"

#include <dmc/model.hpp>
#include <dmc/urdf.hpp>

#include <memory>
#include <string>

namespace dmc::sim {

struct Robot {
  std::string sideFile;  ///< the side file (robot.yaml) it was loaded from
  UrdfDocument urdf;     ///< the URDF `model` came from, read once: the plant builds its Simbody tree from it
  Model model;

  /// Loads a side file (DescriptionError naming the file). Shared: the model is read-only from here on,
  /// so threads may run it at once.
  static std::shared_ptr<const Robot> load(const std::string& sideFile) {
    auto r = std::make_shared<Robot>();
    r->sideFile = sideFile;
    r->model = urdf::loadRobot(sideFile);
    r->urdf = UrdfDocument::read(urdf::resolveUrdfPath(sideFile));
    return r;
  }
};

}  // namespace dmc::sim
