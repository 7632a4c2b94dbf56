// Numbers on the command lines of dmc-cosim, dmc-replay and dmc-model: the whole argument must be the
// number (std::stod took "0.05abc" as 0.05, and std::stoull "-1" as 2^64 - 1), finite, and in range.
#pragma once

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace dmc::sim::cli {

/// The whole of `text` as a finite number in [lo, hi]; std::invalid_argument otherwise.
inline double number(const std::string& text, double lo, double hi) {
  const char* b = text.c_str();
  char* end = nullptr;
  const double v = std::strtod(b, &end);
  if (end == b || *end != '\0' || !std::isfinite(v) || v < lo || v > hi)
    throw std::invalid_argument("'" + text + "' is not a number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return v;
}

/// The whole of `text` as a whole number in [lo, hi] (decimal digits, an optional sign).
inline long long whole(const std::string& text, long long lo, long long hi) {
  const char* b = text.c_str();
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(b, &end, 10);
  if (end == b || *end != '\0' || errno == ERANGE || v < lo || v > hi)
    throw std::invalid_argument("'" + text + "' is not a whole number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return v;
}

}  // namespace dmc::sim::cli
