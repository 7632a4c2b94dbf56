// The one JSON writer's pieces (dmc-cosim's summary.json, dmc-plan's best.json, dmc-model's reports): a
// string escaped per RFC 8259 and a number written exactly enough to compare runs, NaN and infinities as
// null (JSON has no literal for them).
#pragma once

#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>

namespace dmc::config {

/// `v` as a JSON string literal: quotes and backslashes escaped, control characters as \u00XX.
inline std::string jsonString(const std::string& v) {
  std::string o = "\"";
  for (const char c : v) {
    if (c == '"' || c == '\\') {
      o += '\\';
      o += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char b[8];
      std::snprintf(b, sizeof b, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
      o += b;
    } else {
      o += c;
    }
  }
  return o + "\"";
}

/// `v` with 9 significant digits, or null when it is not finite.
inline std::string jsonNumber(double v) {
  if (!std::isfinite(v)) return "null";
  std::ostringstream ss;
  ss.precision(9);
  ss << v;
  return ss.str();
}

}  // namespace dmc::config
