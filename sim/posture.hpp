// Initial postures for scenarios, computed from the model's own kinematics.
#pragma once

#include "plant.hpp"

#include <dmc/model.hpp>

namespace dmc::sim {

/// Sitting on the table's front edge: thighs horizontal (hip pitch -pi/2), shanks hanging (knee +pi/2),
/// torso upright, arms straight down beside the thighs; the root placed so that the lowest seat sphere
/// is `clearance` above the table top and the knees `kneeOverhang` beyond the table's front (+x) edge.
/// Joints the model lacks are left at 0. Throws if the model has no hip pitch / knee joints by the JAXON
/// names (LEG_JOINT2 / LEG_JOINT3).
VecX sittingConfiguration(const Model& model, const TableParams& table, double clearance = 0.001,
                          double kneeOverhang = 0.03);

}  // namespace dmc::sim
