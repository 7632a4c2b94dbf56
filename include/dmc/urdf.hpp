// Robot description loading: URDF (through urdfdom) plus the dmc side file (YAML), see
// docs/robot-description.md. This is the one compiled part of the library: link dmc::urdf.
#pragma once

#include <dmc/model.hpp>
#include <dmc/model_builder.hpp>

#include <map>
#include <string>
#include <vector>

namespace dmc::urdf {

/// A tolerated defect of a description (code, element, printable message); the codes are listed in
/// docs/robot-description.md ("Tolerance and warnings").
using LoadWarning = DescriptionWarning;

/// A mesh file a link's <visual> or <collision> names. Kinematics and dynamics never need it; a viewer does.
struct MeshFile {
  std::string link;
  bool collision = false;  ///< false: <visual>
  std::string uri;         ///< as the URDF writes it (package://, file:// or a path relative to the URDF)
  std::string path;        ///< the file it resolves to; empty when it cannot be resolved
};

/// What a load found besides the model: the warnings and the mesh files.
struct LoadReport {
  std::vector<LoadWarning> warnings;
  std::vector<MeshFile> meshes;
};

struct LoadOptions {
  JointType root = JointType::FreeFlyer;  ///< FreeFlyer (humanoids) or Fixed (arms on a base)
  /// Every warning becomes an error: the DescriptionError lists them all.
  bool strict = false;
  /// How <mimic> joints are loaded (a side file's `mimic:` key overrides it). Only Independent is
  /// implemented; Follow is rejected with a DescriptionError naming the joint.
  MimicPolicy mimic = MimicPolicy::Independent;
  /// eps of the inertia tolerance (ModelBuilder, docs/robot-description.md).
  double inertiaTolerance = 1e-6;
  /// package://NAME/... resolution for a URDF loaded alone: NAME (or a NAME/dir prefix) -> folder. A side
  /// file's `packages:` map is used instead (its folders relative to the side file). ROS_PACKAGE_PATH after.
  std::map<std::string, std::string> packages{};
  /// When set, receives the warnings and the mesh files (the library never prints).
  LoadReport* report = nullptr;
};

/// Build a model from a URDF file alone (no motors, sensors or contacts).
/// Throws dmc::DescriptionError naming the file, the element and the problem.
Model loadUrdf(const std::string& path, const LoadOptions& options = {});

/// Build a model from URDF text; `source` names it in error messages.
Model loadUrdfString(const std::string& xml, const std::string& source, const LoadOptions& options = {});

/// Build a model from a robot description: a side file (.yaml/.yml) that names its URDF, or a URDF alone.
Model loadRobot(const std::string& path, const LoadOptions& options = {});

/// The URDF path that a side file names, resolved relative to the side file (for the simulator, which
/// builds its plant from the same URDF). For a .urdf path returns the path itself.
std::string resolveUrdfPath(const std::string& path);

/// The URDF text as urdfdom can parse it: a <robot> element without a name gets `fallbackName` (urdfdom
/// refuses an unnamed robot; Pinocchio's users meet such files). Sets *renamed when it did. The Simbody
/// plant parses through this too, so the two read the same text.
std::string parsableUrdfText(const std::string& xml, const std::string& fallbackName, bool* renamed = nullptr);

/// The file a package://NAME/rest, file://path or relative `uri` names: `packages` (NAME or the longest
/// NAME/dir prefix -> folder) first, then each folder of ROS_PACKAGE_PATH (folder/NAME/rest); a relative
/// path is taken relative to `baseDir` (the URDF's folder). Empty when no such file exists.
std::string resolveResource(const std::string& uri, const std::string& baseDir,
                            const std::map<std::string, std::string>& packages);

/// The same, for a file that is needed now: throws DescriptionError naming the URI when it does not resolve.
std::string requireResource(const std::string& uri, const std::string& baseDir,
                            const std::map<std::string, std::string>& packages);

/// The text of a side-file skeleton for `urdfPath` (dmc-model init): every moving joint with a motor entry
/// to fill in (the loader refuses the placeholders until they are edited), force/torque and IMU frames
/// proposed from link names and <sensor> elements, sole, palm and thigh-back contacts proposed from the
/// leg and arm chains. `urdfRelative` is how the skeleton names the URDF (relative to where it is written).
/// An IMU on a link other than the root is not proposed (written as a comment; OnlineSystem refuses it):
/// each such one adds a message to `warnings` when given.
std::string sideFileSkeleton(const std::string& urdfPath, const std::string& urdfRelative,
                             std::vector<std::string>* warnings = nullptr);

/// The placeholder sideFileSkeleton writes for every value a person must supply.
inline constexpr const char* kFillIn = "FILL_IN";

}  // namespace dmc::urdf
