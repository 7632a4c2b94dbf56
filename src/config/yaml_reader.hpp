// Typed reading of YAML configuration (side files, scenarios): every access names the file and the key
// path in its error, unknown keys are errors. Internal to the compiled parts (dmc::urdf, sim/), not part
// of the header-only library.
//
// The same reader serves two kinds of file: a robot's side file (a bad value is a DescriptionError, the
// default) and a configuration -- scenario, motion, plan, planning file, --set edits (ConfigError).
#pragma once

#include <dmc/errors.hpp>
#include <dmc/model.hpp>

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <string>
#include <vector>

namespace dmc::config {

/// Which exception a reading error is.
enum class FileKind { Description, Config };

[[noreturn]] inline void raise(FileKind kind, const std::string& message) {
  if (kind == FileKind::Config) throw ConfigError(message);
  throw DescriptionError(message);
}

class Yaml {
 public:
  Yaml(YAML::Node n, std::string file, std::string path = "", FileKind kind = FileKind::Description)
      : n_(std::move(n)), file_(std::move(file)), path_(std::move(path)), kind_(kind) {}
  /// The top level of a configuration file (errors are ConfigError).
  static Yaml config(YAML::Node n, std::string file) { return {std::move(n), std::move(file), "", FileKind::Config}; }

  [[noreturn]] void fail(const std::string& what) const {
    raise(kind_, file_ + ": " + (path_.empty() ? std::string("(top level)") : path_) + ": " + what);
  }
  std::string key(const std::string& k) const { return path_.empty() ? k : path_ + "." + k; }
  bool has(const std::string& k) const { return n_.IsMap() && n_[k]; }
  Yaml child(const std::string& k) const {
    if (!n_.IsMap()) fail("must be a mapping");
    YAML::Node c = n_[k];
    if (!c) at(n_, key(k)).fail("required key is missing");
    return at(c, key(k));
  }
  void allowOnly(std::initializer_list<const char*> keys) const { allowOnlyRange(keys); }
  template <class Range>
  void allowOnlyRange(const Range& keys) const {
    if (!n_.IsMap()) fail("must be a mapping");
    for (const auto& kv : n_) {
      const std::string k = kv.first.as<std::string>();
      bool ok = false;
      for (const auto& a : keys) ok = ok || k == a;
      if (!ok) {
        std::string list;
        for (const auto& a : keys) list += std::string(list.empty() ? "" : ", ") + a;
        at(kv.second, key(k)).fail("unknown key (expected one of: " + list + ")");
      }
    }
  }
  std::string str() const {
    if (!n_.IsScalar()) fail("must be a string");
    return n_.as<std::string>();
  }
  double num() const {
    if (!n_.IsScalar()) fail("must be a number");
    double v;
    try {
      v = n_.as<double>();
    } catch (const YAML::Exception&) {
      fail("'" + n_.as<std::string>() + "' is not a number");
    }
    if (!std::isfinite(v)) fail("must be finite");
    return v;
  }
  /// A boolean by the YAML 1.2 core schema: a plain scalar true, True, TRUE, false, False or FALSE (or one
  /// tagged !!bool). Everything else is an error naming the file and key: YAML 1.1's yes/no/on/off/y/n
  /// (which yaml-cpp's as<bool> would take), 1/0 and quoted 'true' (a string in YAML 1.2), so that a
  /// typo or a value meant for another schema never silently reads as false.
  bool boolean() const {
    if (!n_.IsScalar()) fail("must be true or false");
    const std::string& v = n_.Scalar();
    if (n_.Tag() != "?" && n_.Tag() != "tag:yaml.org,2002:bool") fail("must be true or false (is the string '" + v + "')");
    if (v == "true" || v == "True" || v == "TRUE") return true;
    if (v == "false" || v == "False" || v == "FALSE") return false;
    fail("must be true or false (is '" + v + "')");
  }
  double positive() const {
    const double v = num();
    if (!(v > 0.0)) fail("must be > 0 (is " + std::to_string(v) + ")");
    return v;
  }
  Vec3 vec3() const {
    if (!n_.IsSequence() || n_.size() != 3) fail("must be a list of 3 numbers");
    Vec3 v;
    for (int i = 0; i < 3; ++i) v[i] = item(i).num();
    return v;
  }
  const YAML::Node& node() const { return n_; }
  template <class F>
  void forEachMapItem(F&& f) const {
    if (!n_.IsMap()) fail("must be a mapping");
    for (const auto& kv : n_) f(kv.first.as<std::string>(), at(kv.second, key(kv.first.as<std::string>())));
  }
  template <class F>
  void forEachListItem(F&& f) const {
    if (!n_.IsSequence()) fail("must be a list");
    for (std::size_t i = 0; i < n_.size(); ++i) f(item(i));
  }
  /// List item i, its errors naming the file and "<path>[i]".
  Yaml item(std::size_t i) const { return at(n_[i], path_ + "[" + std::to_string(i) + "]"); }

 private:
  Yaml at(const YAML::Node& n, std::string path) const { return {n, file_, std::move(path), kind_}; }
  YAML::Node n_;
  std::string file_, path_;
  FileKind kind_;
};


/// The text of a file, or an error of `kind` naming it (missing, a directory, unreadable).
inline std::string readTextFile(const std::string& path, FileKind kind = FileKind::Description) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) raise(kind, path + ": file does not exist");
  if (std::filesystem::is_directory(path, ec)) raise(kind, path + ": is a directory, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) raise(kind, path + ": cannot be opened");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// A mapping anywhere under `n` that has the same scalar key twice is an error naming the file, the key
/// and both lines: yaml-cpp keeps both entries, Yaml::has/child would read the first and forEachMapItem
/// visit both, so one of the two values would be lost without a word. Each collection is walked once
/// (`visited`, by node identity): an alias makes the document a graph, `x: &a [*a]` a cycle, and nested
/// aliases grow the tree exponentially; a shared node's keys are the same wherever it is used.
inline void rejectDuplicateKeys(const YAML::Node& n, const std::string& path, FileKind kind,
                                std::vector<YAML::Node>& visited) {
  if (!n.IsSequence() && !n.IsMap()) return;
  for (const YAML::Node& v : visited)
    if (v.is(n)) return;
  visited.push_back(n);
  if (n.IsSequence())
    for (const YAML::Node& c : n) rejectDuplicateKeys(c, path, kind, visited);
  if (!n.IsMap()) return;
  std::vector<std::pair<std::string, int>> seen;  // key, line (a load-time walk: small maps)
  for (const auto& kv : n) {
    if (kv.first.IsScalar()) {
      const std::string& k = kv.first.Scalar();
      const int line = kv.first.Mark().line + 1;
      for (const auto& [sk, sl] : seen)
        if (sk == k)
          raise(kind, path + ": line " + std::to_string(line) + ": key '" + k + "' appears twice in the same mapping (first at line " +
                          std::to_string(sl) + ")");
      seen.emplace_back(k, line);
    }
    rejectDuplicateKeys(kv.second, path, kind, visited);
  }
}

inline void rejectDuplicateKeys(const YAML::Node& n, const std::string& path, FileKind kind) {
  std::vector<YAML::Node> visited;  // a load-time walk
  rejectDuplicateKeys(n, path, kind, visited);
}

/// Parse a YAML file; syntax errors and duplicate keys name the file and the line.
inline YAML::Node parseYamlFile(const std::string& path, const std::string& text, FileKind kind = FileKind::Description) {
  YAML::Node n;
  try {
    n = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    raise(kind, path + ": YAML syntax error at line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  if (!n || n.IsNull()) raise(kind, path + ": the file is empty");
  rejectDuplicateKeys(n, path, kind);
  return n;
}

/// A configuration file read and parsed (errors are ConfigError naming the file).
inline YAML::Node parseConfigFile(const std::string& path) {
  return parseYamlFile(path, readTextFile(path, FileKind::Config), FileKind::Config);
}

/// "a.b.0.c" as its keys (list items by index). An empty path or an empty key (a leading, trailing or
/// doubled dot) is a ConfigError that begins with `context`.
inline std::vector<std::string> splitKeyPath(const std::string& path, const std::string& context) {
  std::vector<std::string> keys;
  std::size_t from = 0;
  for (;;) {
    const std::size_t dot = path.find('.', from);
    keys.push_back(path.substr(from, dot == std::string::npos ? std::string::npos : dot - from));
    if (keys.back().empty()) throw ConfigError(context + ": empty key in the path '" + path + "'");
    if (dot == std::string::npos) return keys;
    from = dot + 1;
  }
}

namespace detail {
// Recursion, not a walking YAML::Node variable: assigning to a yaml-cpp node handle rewrites the node.
inline void setPath(YAML::Node node, const std::vector<std::string>& keys, std::size_t i, const YAML::Node& value,
                    const std::string& edit) {
  const std::string& k = keys[i];
  if (node.IsSequence()) {
    char* end = nullptr;
    const long idx = std::strtol(k.c_str(), &end, 10);
    if (k.empty() || *end != '\0' || idx < 0 || static_cast<std::size_t>(idx) >= node.size())
      throw ConfigError("--set " + edit + ": '" + k + "' is not an item of that list (it has " +
                       std::to_string(node.size()) + ")");
    if (i + 1 == keys.size()) node[static_cast<std::size_t>(idx)] = value;
    else setPath(node[static_cast<std::size_t>(idx)], keys, i + 1, value, edit);
    return;
  }
  if (node.IsDefined() && !node.IsMap() && !node.IsNull()) throw ConfigError("--set " + edit + ": '" + k + "' is below a plain value");
  if (i + 1 == keys.size()) node[k] = value;
  else setPath(node[k], keys, i + 1, value, edit);
}
}  // namespace detail

namespace detail {
// Recursion, not a walking node variable, as in setPath; `found` is called with the node at the path.
template <class F>
bool atPath(const YAML::Node& n, const std::vector<std::string>& keys, std::size_t i, F&& found) {
  if (i == keys.size()) return found(n);
  const std::string& k = keys[i];
  if (n.IsSequence()) {
    char* end = nullptr;
    const long idx = std::strtol(k.c_str(), &end, 10);
    if (k.empty() || *end || idx < 0 || static_cast<std::size_t>(idx) >= n.size()) return false;
    return atPath(n[static_cast<std::size_t>(idx)], keys, i + 1, found);
  }
  if (!n.IsMap() || !n[k]) return false;
  return atPath(n[k], keys, i + 1, found);
}
}  // namespace detail

/// Whether a key path of a YAML tree ("a.b.0.c", list items by index) names a node. `n` is only read
/// (const access creates no nodes), so several threads may ask the same tree.
inline bool hasPath(const YAML::Node& n, const std::string& path) {
  return detail::atPath(n, splitKeyPath(path, path), 0, [](const YAML::Node&) { return true; });
}

/// The number at a key path of a YAML tree, if there is one (as hasPath).
inline bool numberAt(const YAML::Node& n, const std::string& path, double& out) {
  return detail::atPath(n, splitKeyPath(path, path), 0, [&](const YAML::Node& v) {
    if (!v.IsScalar()) return false;
    try {
      out = v.as<double>();
      return true;
    } catch (const YAML::Exception&) {
      return false;
    }
  });
}

/// Applies "key.path=value" edits to a parsed file (list items by index, the value is YAML), in order. A
/// path through a missing list item, below a plain value or with an empty key is a ConfigError naming the
/// edit.
inline void applyEdits(YAML::Node root, const std::vector<std::string>& edits) {
  for (const std::string& edit : edits) {
    const std::size_t eq = edit.find('=');
    if (eq == std::string::npos || eq == 0) throw ConfigError("--set " + edit + ": expected KEY.PATH=VALUE");
    const std::vector<std::string> keys = splitKeyPath(edit.substr(0, eq), "--set " + edit);
    YAML::Node value;
    try {
      value = YAML::Load(edit.substr(eq + 1));
    } catch (const YAML::Exception& e) {
      throw ConfigError("--set " + edit + ": the value is not YAML: " + e.msg);
    }
    rejectDuplicateKeys(value, "--set " + edit, FileKind::Config);
    detail::setPath(root, keys, 0, value, edit);
  }
}

}  // namespace dmc::config
