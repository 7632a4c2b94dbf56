// Numbers on the command lines of dmc-cosim, dmc-replay and dmc-model: the whole argument must be the
// number (std::stod took "0.05abc" as 0.05, and std::stoull "-1" as 2^64 - 1), finite, and in range.
#pragma once

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace dmc::sim::cli {

/// "'text' is not a <what> in [lo, hi]", the bounds as %g (std::to_string prints 1e-9 as 0.000000).
inline std::invalid_argument outOfRange(const std::string& text, const char* what, double lo, double hi) {
  char range[64];
  std::snprintf(range, sizeof range, "[%g, %g]", lo, hi);
  return std::invalid_argument("'" + text + "' is not " + what + " in " + range);
}

/// The whole of `text` as a finite number in [lo, hi]; std::invalid_argument otherwise.
inline double number(const std::string& text, double lo, double hi) {
  const char* b = text.c_str();
  char* end = nullptr;
  const double v = std::strtod(b, &end);
  if (end == b || *end != '\0' || !std::isfinite(v) || v < lo || v > hi)
    throw outOfRange(text, "a number", lo, hi);
  return v;
}

/// The whole of `text` as a whole number in [lo, hi] (decimal digits, an optional sign).
inline long long whole(const std::string& text, long long lo, long long hi) {
  const char* b = text.c_str();
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(b, &end, 10);
  if (end == b || *end != '\0' || errno == ERANGE || v < lo || v > hi)
    throw outOfRange(text, "a whole number", static_cast<double>(lo), static_cast<double>(hi));
  return v;
}

}  // namespace dmc::sim::cli
