// The checks a controller config struct's check() is made of: each throws dmc::ConfigError naming the
// field (as "Struct.field"), the rule with its unit and the value, e.g.
//   "LipmStabilizerConfig.dt: must be > 0 s, got -1".
// NaN fails every rule. The message is built only on failure.
#pragma once

#include <dmc/errors.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace dmc::config_check {

/// `value` in 6 significant digits when that reads back exactly (-1, 0.002, nan), else in 17.
inline std::string format(double value) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", value);
  if (std::strtod(buf, nullptr) != value) std::snprintf(buf, sizeof buf, "%.17g", value);
  return buf;
}

[[noreturn]] inline void fail(const char* field, const char* rule, const char* unit, double value) {
  std::string msg = std::string(field) + ": must be " + rule;
  if (unit && *unit) msg += std::string(" ") + unit;
  throw ConfigError(msg + ", got " + format(value));
}

inline void positive(const char* field, double v, const char* unit) {
  if (!(v > 0.0)) fail(field, "> 0", unit, v);
}
inline void nonNegative(const char* field, double v, const char* unit) {
  if (!(v >= 0.0)) fail(field, ">= 0", unit, v);
}
inline void finite(const char* field, double v, const char* unit) {
  if (!std::isfinite(v)) fail(field, "finite", unit, v);
}
/// Every coefficient of a vector field ("Struct.field[i]" in the message).
template <class V>
void positiveEach(const char* field, const V& v, const char* unit) {
  for (decltype(v.size()) i = 0; i < v.size(); ++i)
    if (!(v[i] > 0.0)) fail((std::string(field) + "[" + std::to_string(i) + "]").c_str(), "> 0", unit, v[i]);
}
template <class V>
void nonNegativeEach(const char* field, const V& v, const char* unit) {
  for (decltype(v.size()) i = 0; i < v.size(); ++i)
    if (!(v[i] >= 0.0)) fail((std::string(field) + "[" + std::to_string(i) + "]").c_str(), ">= 0", unit, v[i]);
}

}  // namespace dmc::config_check
