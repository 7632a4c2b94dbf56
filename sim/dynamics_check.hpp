// Compares dmc's mass matrix, generalized gravity and inverse dynamics with Simbody's on random states.
#pragma once

#include <dmc/model.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

namespace dmc::sim {

struct DynamicsCheckResult {
  int samples = 0;
  double massMatrix = 0.0;       ///< max over samples of |M_dmc - M_simbody|_F / |M_simbody|_F
  double gravity = 0.0;          ///< same for g(q)
  double inverseDynamics = 0.0;  ///< same for ID(q, v, a), with external wrenches on every contact frame
  /// The largest of the three; +infinity when any is NaN or infinite (a non-finite model or result), so
  /// `worst() <= tol` fails (std::max would drop a NaN and report the others).
  double worst() const {
    if (!finite()) return std::numeric_limits<double>::infinity();
    return std::max(massMatrix, std::max(gravity, inverseDynamics));
  }
  bool finite() const { return std::isfinite(massMatrix) && std::isfinite(gravity) && std::isfinite(inverseDynamics); }
};

/// `urdfPath` must be the URDF `model` was built from.
DynamicsCheckResult checkDynamicsAgainstSimbody(const Model& model, const std::string& urdfPath, int samples,
                                                std::uint64_t seed = 1);

}  // namespace dmc::sim
