// A robot as the co-simulation needs it, loaded once and shared by every run that uses it (dmc-plan's
// candidates, the tests): dmc's model and the files the plant builds its Simbody tree from. A run never
// loads a robot itself.
#pragma once

#include <dmc/model.hpp>
#include <dmc/urdf.hpp>

#include <memory>
#include <string>

namespace dmc::sim {

struct Robot {
  std::string sideFile;  ///< the side file (robot.yaml) it was loaded from
  std::string urdfPath;  ///< the URDF `model` came from: the plant reads it for its Simbody tree
  Model model;

  /// Loads a side file (DescriptionError naming the file). Shared: the model is read-only from here on,
  /// so threads may run it at once.
  static std::shared_ptr<const Robot> load(const std::string& sideFile) {
    auto r = std::make_shared<Robot>();
    r->sideFile = sideFile;
    r->model = urdf::loadRobot(sideFile);
    r->urdfPath = urdf::resolveUrdfPath(sideFile);
    return r;
  }
};

}  // namespace dmc::sim
