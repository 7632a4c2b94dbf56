// Compares dmc's mass matrix, generalized gravity and inverse dynamics with Simbody's on random states.
#pragma once

#include <dmc/model.hpp>

#include <cstdint>
#include <string>

namespace dmc::sim {

struct DynamicsCheckResult {
  int samples = 0;
  double massMatrix = 0.0;       ///< max over samples of |M_dmc - M_simbody|_F / |M_simbody|_F
  double gravity = 0.0;          ///< same for g(q)
  double inverseDynamics = 0.0;  ///< same for ID(q, v, a), with external wrenches on every contact frame
  double worst() const { return std::max(massMatrix, std::max(gravity, inverseDynamics)); }
};

/// `urdfPath` must be the URDF `model` was built from.
DynamicsCheckResult checkDynamicsAgainstSimbody(const Model& model, const std::string& urdfPath, int samples,
                                                std::uint64_t seed = 1);

}  // namespace dmc::sim
