// Robot description loading: URDF (through urdfdom) plus the dmc side file (YAML), see
// docs/robot-description.md. This is the one compiled part of the library: link dmc::urdf.
#pragma once

#include <dmc/model.hpp>

#include <string>

namespace dmc::urdf {

struct LoadOptions {
  JointType root = JointType::FreeFlyer;  ///< FreeFlyer (humanoids) or Fixed (arms on a base)
};

/// Build a model from a URDF file alone (no motors, sensors or contacts).
/// Throws dmc::ModelError naming the file, the element and the problem.
Model loadUrdf(const std::string& path, const LoadOptions& options = {});

/// Build a model from URDF text; `source` names it in error messages.
Model loadUrdfString(const std::string& xml, const std::string& source, const LoadOptions& options = {});

/// Build a model from a robot description: a side file (.yaml/.yml) that names its URDF, or a URDF alone.
Model loadRobot(const std::string& path, const LoadOptions& options = {});

/// The URDF path that a side file names, resolved relative to the side file (for the simulator, which
/// builds its plant from the same URDF). For a .urdf path returns the path itself.
std::string resolveUrdfPath(const std::string& path);

}  // namespace dmc::urdf
