// Scenario sections with a file of their own (sim/scenario.cpp reads the rest). Each reader has its writer
// beside it, field for field, for the resolved scenario.yaml.
#pragma once

#include "plant_errors.hpp"

#include <ostream>

namespace dmc::config {
class Yaml;
}

namespace dmc::sim {

/// `plant_errors:` (sim/plant_errors.hpp); bad values are ConfigErrors naming the file and the key. Names
/// are checked against the robot when the run is prepared.
void readPlantErrors(const config::Yaml& y, PlantErrors& e);
/// Written only when it differs from the nominal plant (the nominal resolved file stays as it was).
void writePlantErrors(std::ostream& o, const PlantErrors& e);

}  // namespace dmc::sim
