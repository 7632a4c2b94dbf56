// The one JSON writer's pieces (dmc-cosim's summary.json, dmc-plan's best.json, dmc-model's reports): a
// string escaped per RFC 8259 and a number written exactly enough to compare runs, NaN and infinities as
// null (JSON has no literal for them).
#pragma once

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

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

/// Writes one JSON document to a stream: every key and string through jsonString, every real number
/// through jsonNumber, integers exactly. Each object or array is either multi-line (one member a line,
/// indented two spaces a level) or inline ("{"a": 1, "b": 2}"), as the caller chooses for readability;
/// the document ends with a newline. Misuse (a value without a key in an object, an unclosed container)
/// is a programming error (std::logic_error).
class JsonWriter {
 public:
  explicit JsonWriter(std::ostream& out) : out_(out) {}

  JsonWriter& beginObject(bool multiline = false) { return open('{', multiline, true); }
  JsonWriter& beginArray(bool multiline = false) { return open('[', multiline, false); }
  JsonWriter& end() {
    if (stack_.empty() || pendingKey_) throw std::logic_error("JsonWriter: end() without an open container");
    const Level l = stack_.back();
    stack_.pop_back();
    if (l.multiline) newline(stack_.size());
    out_ << (l.object ? '}' : ']');
    if (stack_.empty()) out_ << '\n';
    return *this;
  }
  /// The next member's key (objects only).
  JsonWriter& key(const std::string& k) {
    if (stack_.empty() || !stack_.back().object || pendingKey_) throw std::logic_error("JsonWriter: a key outside an object");
    separate();
    out_ << jsonString(k) << ": ";
    pendingKey_ = true;
    return *this;
  }
  JsonWriter& value(double v) { return raw(jsonNumber(v)); }
  JsonWriter& value(int v) { return raw(std::to_string(v)); }
  JsonWriter& value(long v) { return raw(std::to_string(v)); }
  JsonWriter& value(long long v) { return raw(std::to_string(v)); }
  JsonWriter& value(unsigned v) { return raw(std::to_string(v)); }
  JsonWriter& value(unsigned long v) { return raw(std::to_string(v)); }
  JsonWriter& value(unsigned long long v) { return raw(std::to_string(v)); }
  JsonWriter& value(bool v) { return raw(v ? "true" : "false"); }
  JsonWriter& value(const std::string& v) { return raw(jsonString(v)); }
  JsonWriter& value(const char* v) { return raw(jsonString(v)); }
  /// key(k).value(v).
  template <class T>
  JsonWriter& member(const std::string& k, const T& v) {
    return key(k).value(v);
  }

 private:
  struct Level {
    bool multiline, object, first;
  };
  JsonWriter& open(char c, bool multiline, bool object) {
    beforeValue();
    out_ << c;
    stack_.push_back({multiline, object, true});
    return *this;
  }
  JsonWriter& raw(const std::string& text) {
    if (stack_.empty()) throw std::logic_error("JsonWriter: a value outside the document's object or array");
    beforeValue();
    out_ << text;
    return *this;
  }
  /// A value: after its key in an object, else the next item of an array.
  void beforeValue() {
    if (pendingKey_) {
      pendingKey_ = false;
      return;
    }
    if (stack_.empty()) return;  // the document's own container
    if (stack_.back().object) throw std::logic_error("JsonWriter: an object member without a key");
    separate();
  }
  void separate() {
    Level& l = stack_.back();
    if (!l.first) out_ << ',';
    if (l.multiline) newline(stack_.size());
    else if (!l.first) out_ << ' ';
    l.first = false;
  }
  void newline(std::size_t depth) { out_ << '\n' << std::string(2 * depth, ' '); }

  std::ostream& out_;
  std::vector<Level> stack_;
  bool pendingKey_ = false;
};

}  // namespace dmc::config
