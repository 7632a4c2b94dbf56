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

[[noreturn]] inline void argumentIndexError(const char* what, long long index, long long count) {
  throw std::invalid_argument(std::string(what) + " is " + std::to_string(index) + ", expected an index in [0, " +
                              std::to_string(count) + ")");
}

}  // namespace dmc::detail

#ifdef DMC_NO_ARGUMENT_CHECKS
// Unevaluated (sizeof), so the arguments count as used and nothing runs.
#define DMC_CHECK_ARGUMENT_SIZE(size, expected, what) \
  ((void)sizeof(static_cast<long long>(size) == static_cast<long long>(expected)), (void)sizeof(what))
#define DMC_CHECK_ARGUMENT_INDEX(index, count, what) \
  ((void)sizeof(static_cast<long long>(index) < static_cast<long long>(count)), (void)sizeof(what))
#else
/// Throws std::invalid_argument "<what> has size <size>, expected <expected>" when they differ.
#define DMC_CHECK_ARGUMENT_SIZE(size, expected, what)                                              \
  do {                                                                                             \
    if (static_cast<long long>(size) != static_cast<long long>(expected))                          \
      ::dmc::detail::argumentSizeError((what), static_cast<long long>(size), static_cast<long long>(expected)); \
  } while (false)
/// Throws std::invalid_argument "<what> is <index>, expected an index in [0, <count>)" outside that range
/// (kInvalidIndex, -1, included).
#define DMC_CHECK_ARGUMENT_INDEX(index, count, what)                                                \
  do {                                                                                              \
    if (static_cast<long long>(index) < 0 || static_cast<long long>(index) >= static_cast<long long>(count)) \
      ::dmc::detail::argumentIndexError((what), static_cast<long long>(index), static_cast<long long>(count)); \
  } while (false)
#endif
