// Test helpers for the Simbody side.
#pragma once

#include "test_support.hpp"

#include "plant.hpp"

namespace dmc::test {

/// Nothing to touch: no ground, no table.
inline sim::SceneParams emptyScene() {
  sim::SceneParams s;
  s.ground = false;
  s.table.enabled = false;
  return s;
}

}  // namespace dmc::test
