// Initial postures for scenarios, computed from the model's own kinematics.
#pragma once

#include "plant.hpp"

#include <dmc/model.hpp>

namespace dmc::sim {

/// The model's posture of that name (side file `postures:`); ConfigError when it has none.
const NamedPosture& posture(const Model& model, const std::string& name);

/// Sitting on the table's front (+x) edge in posture p: its joint values set (clamped to the limits), the
/// root placed so that the lowest sphere of its seat links (and of the root) is `clearance` above the
/// table top and its overhang link's origin p.overhang beyond the table's front edge, the root's y at
/// the table's centre; then its hands reach the top (NamedPosture::Reach). DescriptionError for a posture
/// without seat links or overhang link.
VecX sittingConfiguration(const Model& model, const NamedPosture& p, const TableParams& table,
                          double clearance = 0.001);

/// The model's `sitting` posture on the table.
inline VecX sittingConfiguration(const Model& model, const TableParams& table) {
  return sittingConfiguration(model, posture(model, "sitting"), table);
}

}  // namespace dmc::sim
