// dmc: dynamic multi-contact whole-body control. Umbrella header of the header-only library.
#pragma once

#include <dmc/spatial.hpp>
#include <dmc/model.hpp>
#include <dmc/model_builder.hpp>
#include <dmc/data.hpp>
#include <dmc/configuration.hpp>
#include <dmc/forward_kinematics.hpp>
#include <dmc/jacobian.hpp>
#include <dmc/inverse_kinematics.hpp>
#include <dmc/center_of_mass.hpp>
#include <dmc/crba.hpp>
#include <dmc/tree_cholesky.hpp>
#include <dmc/generalized_gravity.hpp>
#include <dmc/rnea.hpp>
#include <dmc/energy.hpp>
#include <dmc/errors.hpp>
