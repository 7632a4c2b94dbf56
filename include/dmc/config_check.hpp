// The checks a controller config struct's check() is made of (config_check::Fields, one call per rule over
// a list of fields): each throws dmc::ConfigError naming the field (as "Struct.field"), the rule with its
// unit and the value, e.g.
//   "LipmStabilizerConfig.dt: must be > 0 s, got -1".
// NaN fails every rule. The message is built only on failure.
#pragma once

#include <dmc/errors.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <initializer_list>
#include <string>

namespace dmc::config_check {

/// `value` in 6 significant digits when that reads back exactly (-1, 0.002, nan), else in 17.
inline std::string format(double value) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", value);
  if (std::strtod(buf, nullptr) != value) std::snprintf(buf, sizeof buf, "%.17g", value);
  return buf;
}

[[noreturn]] inline void fail(const std::string& field, const char* rule, const char* unit, double value) {
  std::string msg = field + ": must be " + rule;
  if (unit && *unit) msg += std::string(" ") + unit;
  throw ConfigError(msg + ", got " + format(value));
}

/// One scalar field: its name (without the struct's), value and unit ("" for none).
struct Field {
  const char* name;
  double value;
  const char* unit;
};

/// The fields of one struct, checked rule by rule in the order given; the first bad one throws.
class Fields {
 public:
  explicit Fields(const char* structName) : struct_(structName) {}
  const Fields& positive(std::initializer_list<Field> fs) const {
    return each(fs, "> 0", [](double v) { return v > 0.0; });
  }
  const Fields& nonNegative(std::initializer_list<Field> fs) const {
    return each(fs, ">= 0", [](double v) { return v >= 0.0; });
  }
  const Fields& finite(std::initializer_list<Field> fs) const {
    return each(fs, "finite", [](double v) { return std::isfinite(v); });
  }
  /// Every coefficient of a vector field ("Struct.field[i]" in the message) must be > 0 (or >= 0).
  template <class V>
  const Fields& positiveEach(const char* name, const V& v, const char* unit) const {
    return eachCoefficient(name, v, unit, "> 0", [](double x) { return x > 0.0; });
  }
  template <class V>
  const Fields& nonNegativeEach(const char* name, const V& v, const char* unit) const {
    return eachCoefficient(name, v, unit, ">= 0", [](double x) { return x >= 0.0; });
  }

 private:
  template <class Ok>
  const Fields& each(std::initializer_list<Field> fs, const char* rule, Ok ok) const {
    for (const Field& f : fs)
      if (!ok(f.value)) fail(std::string(struct_) + "." + f.name, rule, f.unit, f.value);
    return *this;
  }
  template <class V, class Ok>
  const Fields& eachCoefficient(const char* name, const V& v, const char* unit, const char* rule, Ok ok) const {
    for (decltype(v.size()) i = 0; i < v.size(); ++i)
      if (!ok(v[i])) fail(std::string(struct_) + "." + name + "[" + std::to_string(i) + "]", rule, unit, v[i]);
    return *this;
  }
  const char* struct_;
};

}  // namespace dmc::config_check
