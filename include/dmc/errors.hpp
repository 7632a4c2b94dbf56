// The kinds of failure dmc reports, one exception type each. Every message names its source (the file and
// the key or element, or the algorithm and the argument) so a caller can print it as it is.
//
//   DescriptionError  the robot description (URDF, side file) cannot become a valid model
//   ConfigError       a configuration (scenario, motion, plan, planning file, a controller config struct)
//                     has a bad key or value
//   RuntimeError      something failed while running (a solver, the plant, a file that cannot be written)
//
// All derive from dmc::Error (a std::runtime_error), so `catch (const dmc::Error&)` takes any of them.
// Programming errors (arguments of the wrong size for the model) stay std::invalid_argument: they are bugs
// in the caller, not bad input.
#pragma once

#include <stdexcept>
#include <string>

namespace dmc {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class DescriptionError : public Error {
 public:
  using Error::Error;
};

class ConfigError : public Error {
 public:
  using Error::Error;
};

class RuntimeError : public Error {
 public:
  using Error::Error;
};

/// The name dmc used before the split: a description error.
using ModelError = DescriptionError;

}  // namespace dmc
