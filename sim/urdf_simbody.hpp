// A Simbody multibody tree built directly from a URDF (through urdfdom, not through dmc::Model), so that it
// is an independent reference for dmc's dynamics and, later, the plant of the co-simulation.
//
// Every link becomes a Simbody body (fixed joints are Welds, not merged, unless asked: the plant merges them
// into one body as the loader does, the dynamics check keeps them apart as its independent reference; a
// moving joint that moves no mass is a Weld at q = 0, as the loader holds it fixed; mimic joints are
// independent, as the loader loads them);
// massless links and the rounding of inertias follow the loader's tolerance; revolute and continuous joints
// are Pins, prismatic joints Sliders; the root is a Free mobilizer (or welded to ground).
#pragma once

#include <Simbody.h>

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace dmc::sim {

struct SimbodyTree {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter{system};
  SimTK::GeneralForceSubsystem forces{system};
  std::unique_ptr<SimTK::Force::Gravity> gravity;
  std::string rootLink;
  std::map<std::string, SimTK::MobilizedBodyIndex> linkBody;   ///< every URDF link -> the body it is part of
  std::map<std::string, SimTK::Transform> linkFrame;  ///< every URDF link: its frame in its body's (merged: not identity)
  std::map<std::string, SimTK::MassProperties> linkMass;  ///< every URDF link's own, about its origin, its axes
  std::map<std::string, SimTK::MobilizedBodyIndex> jointBody;  ///< moving joints -> their child body
  SimTK::MobilizedBodyIndex root;
  bool freeRoot = true;
};

/// A URDF's text, read once: a run builds its plant from the text its Robot read at load time, so nothing
/// is read from the file system once the run has been prepared.
struct UrdfDocument {
  std::string path;  ///< where it was read from (names it in errors)
  std::string xml;
  /// Reads the file (std::runtime_error naming it when it cannot be opened).
  static UrdfDocument read(const std::string& path);
};

/// a + b, both measured about one origin in one frame's axes (a massless b adds nothing).
SimTK::MassProperties sumMassProperties(const SimTK::MassProperties& a, const SimTK::MassProperties& b);

/// Builds a Simbody tree from a URDF document. With `realize` (the default) its topology is realized; pass
/// false to add more (contact geometry, environment, forces) and call system.realizeTopology() yourself.
/// With `mergeFixed`, a link on a fixed (or held-fixed) joint is part of its parent's body (linkFrame says
/// where): one body fewer in every realization, as the loader's dmc::Model merges it.
/// Throws std::runtime_error naming the file on a URDF that urdfdom cannot parse.
std::unique_ptr<SimbodyTree> buildSimbodyTree(const UrdfDocument& urdf, bool freeRoot = true,
                                              const SimTK::Vec3& gravity = SimTK::Vec3(0, 0, -9.80665),
                                              bool realize = true, bool mergeFixed = false);
/// The same from a file, read now.
inline std::unique_ptr<SimbodyTree> buildSimbodyTree(const std::string& urdfPath, bool freeRoot = true,
                                                     const SimTK::Vec3& gravity = SimTK::Vec3(0, 0, -9.80665),
                                                     bool realize = true) {
  return buildSimbodyTree(UrdfDocument::read(urdfPath), freeRoot, gravity, realize);
}

}  // namespace dmc::sim
