// Entry checks of the public algorithms, after Pinocchio's PINOCCHIO_CHECK_ARGUMENT_SIZE: the size of each
// vector argument against the model. A wrong size is a programming error of the caller, so it throws
// std::invalid_argument naming the function and the argument ("forwardKinematics: q has size 3, expected
// 40"). One integer comparison each; the message is built only on failure (no allocation otherwise).
//
// Define DMC_NO_ARGUMENT_CHECKS (before including any dmc header, in every translation unit) to compile
// them out; then a wrong size is undefined behaviour, as in Eigen without assertions.
#pragma once

#include <stdexcept>
#include <string>

namespace dmc::detail {

[[noreturn]] inline void argumentSizeError(const char* what, long long size, long long expected) {
  throw std::invalid_argument(std::string(what) + " has size " + std::to_string(size) + ", expected " +
                              std::to_string(expected));
}

}  // namespace dmc::detail

#ifdef DMC_NO_ARGUMENT_CHECKS
// Unevaluated (sizeof), so the arguments count as used and nothing runs.
#define DMC_CHECK_ARGUMENT_SIZE(size, expected, what) \
  ((void)sizeof(static_cast<long long>(size) == static_cast<long long>(expected)), (void)sizeof(what))
#else
/// Throws std::invalid_argument "<what> has size <size>, expected <expected>" when they differ.
#define DMC_CHECK_ARGUMENT_SIZE(size, expected, what)                                              \
  do {                                                                                             \
    if (static_cast<long long>(size) != static_cast<long long>(expected))                          \
      ::dmc::detail::argumentSizeError((what), static_cast<long long>(size), static_cast<long long>(expected)); \
  } while (false)
#endif
