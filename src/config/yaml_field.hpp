// A YAML node with the dotted key path that led to it, so that every config error names its file,
// line, key and value. Private to the config library.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "pmfbc_motion/config/machine_config.hpp"

namespace pmfbc_motion {

class Field {
 public:
  Field(YAML::Node node, std::string path, std::string source)
      : node_(std::move(node)), path_(std::move(path)), source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& why) const {
    std::ostringstream msg;
    msg << source_;
    if (node_ && node_.Mark().line >= 0) msg << ":" << node_.Mark().line + 1;
    msg << ": " << (path_.empty() ? "(top level)" : path_) << ": " << why;
    throw ConfigError(msg.str());
  }

  bool has(const std::string& key) const { return node_.IsMap() && node_[key]; }

  // A map key as a name; a key that is a list or a map (`[a]: 1`, found by fuzz_config) fails.
  std::string keyName(const YAML::Node& key) const {
    if (!key.IsScalar()) fail("a key must be a name, not a list or a map");
    return key.Scalar();
  }

  Field operator[](const std::string& key) const {
    if (!node_.IsMap()) fail("expected a map with key '" + key + "'");
    const YAML::Node child = node_[key];
    if (!child) fail("missing key '" + key + "'");
    return Field(child, path_.empty() ? key : path_ + "." + key, source_);
  }

  Field at(std::size_t i) const {
    return Field(node_[i], path_ + "[" + std::to_string(i) + "]", source_);
  }

  void requireMap(const std::set<std::string>& allowed) const {
    if (!node_.IsMap()) fail("expected a map");
    for (const auto& kv : node_) {
      const std::string key = keyName(kv.first);
      if (allowed.count(key) == 0) {
        std::string list;
        for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
        fail("unknown key '" + key + "' (expected one of: " + list + ")");
      }
    }
  }

  std::vector<std::string> keys() const {
    if (!node_.IsMap() || node_.size() == 0) fail("expected a non-empty map");
    std::vector<std::string> k;
    for (const auto& kv : node_) k.push_back(keyName(kv.first));
    return k;
  }

  double number() const {
    if (!node_.IsScalar()) fail("expected a number");
    double v = 0.0;
    try {
      v = node_.as<double>();
    } catch (const YAML::Exception&) {
      fail("expected a number, got '" + node_.Scalar() + "'");
    }
    if (!std::isfinite(v)) fail("must be finite, got " + node_.Scalar());
    return v;
  }

  double positive() const {
    const double v = number();
    if (!(v > 0.0)) fail("must be > 0, got " + node_.Scalar());
    return v;
  }

  double nonNegative() const {
    const double v = number();
    if (v < 0.0) fail("must be >= 0, got " + node_.Scalar());
    return v;
  }

  std::size_t count(std::size_t min, std::size_t max) const {
    const double v = number();
    if (v != std::floor(v) || v < static_cast<double>(min) || v > static_cast<double>(max)) {
      std::ostringstream msg;
      msg << "must be an integer in [" << min << ", " << max << "], got " << node_.Scalar();
      fail(msg.str());
    }
    return static_cast<std::size_t>(v);
  }

  bool flag() const {
    if (!node_.IsScalar()) fail("expected true or false");
    const std::string& v = node_.Scalar();
    if (v == "true") return true;
    if (v == "false") return false;
    fail("expected true or false, got '" + v + "'");
  }

  std::string text() const {
    if (!node_.IsScalar()) fail("expected a string");
    return node_.Scalar();
  }

  // A number or a non-empty list of at most `max` numbers.
  std::vector<double> numbers(std::size_t max = 64) const {
    if (node_.IsScalar()) return {number()};
    if (!node_.IsSequence() || node_.size() == 0) fail("expected a non-empty list of numbers");
    if (node_.size() > max)
      fail("at most " + std::to_string(max) + " numbers, got " + std::to_string(node_.size()));
    std::vector<double> v;
    for (std::size_t i = 0; i < node_.size(); ++i) v.push_back(at(i).number());
    return v;
  }

  std::size_t size() const {
    if (!node_.IsSequence()) fail("expected a list");
    return node_.size();
  }

  const std::string& path() const { return path_; }

 private:
  YAML::Node node_;
  std::string path_;
  std::string source_;
};

inline std::string readTextFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open file");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A key given twice in one map: yaml-cpp keeps both and every lookup takes the first, so the second
// would be ignored silently.
inline void refuseDuplicateKeys(const YAML::Node& node, const std::string& path,
                                const std::string& source, int depth = 0) {
  if (depth > 32) throw ConfigError(source + ": " + path + ": nested more than 32 levels");
  if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i)
      refuseDuplicateKeys(node[i], path + "[" + std::to_string(i) + "]", source, depth + 1);
    return;
  }
  if (!node.IsMap()) return;
  std::set<std::string> seen;
  for (const auto& kv : node) {
    const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : std::string();
    const std::string at = path.empty() ? key : path + "." + key;
    if (kv.first.IsScalar() && !seen.insert(key).second) {
      std::ostringstream msg;
      msg << source << ":" << kv.first.Mark().line + 1 << ": " << at
          << ": duplicate key (given before in the same map)";
      throw ConfigError(msg.str());
    }
    refuseDuplicateKeys(kv.second, at, source, depth + 1);
  }
}

inline YAML::Node parseYamlOnly(const std::string& text, const std::string& source) {
  YAML::Node node;
  try {
    node = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    std::ostringstream msg;
    msg << source << ":" << e.mark.line + 1 << ":" << e.mark.column + 1
        << ": YAML syntax error: " << e.msg;
    throw ConfigError(msg.str());
  }
  refuseDuplicateKeys(node, "", source);
  return node;
}

// The top-level keys of a machine config, whichever component reads it: anything else is a typo
// that would otherwise be ignored.
inline void requireKnownTopLevel(const Field& top) {
  top.requireMap({"sample_time", "unacceptable_zero_radius", "transport_delay", "axes",
                  "nominal_model", "cases", "design_limits", "simulation", "limits", "trajectory"});
}

// A config may start from another: `base: FILE` (relative to this file's directory) reads FILE
// first, and every other top-level key of this file replaces the base's (so
// config/dyna1007_hal.yaml is dyna1007.yaml with the HAL backend's transport delay). Errors in keys
// taken from the base name the base file's key path under this file's name. At most 8 levels.
inline YAML::Node parseYamlText(const std::string& text, const std::string& source, int depth = 0) {
  YAML::Node node = parseYamlOnly(text, source);
  if (!node.IsMap() || !node["base"]) return node;
  const YAML::Node base_key = node["base"];
  if (!base_key.IsScalar() || base_key.Scalar().empty())
    throw ConfigError(source + ": base: expected a file name");
  if (depth >= 8) throw ConfigError(source + ": base: more than 8 levels (a loop?)");
  std::string path = base_key.Scalar();
  const std::size_t slash = source.rfind('/');
  if (path.front() != '/' && slash != std::string::npos) path = source.substr(0, slash + 1) + path;
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext != ".yaml" && ext != ".yml")
    throw ConfigError(source + ": base: '" + path + "' is not a .yaml file");
  std::error_code error;  // the throwing overload throws for e.g. a name too long
  if (!std::filesystem::is_regular_file(path, error))
    throw ConfigError(source + ": base: '" + path + "' is not a file" +
                      (error ? " (" + error.message() + ")" : std::string()));
  YAML::Node merged = YAML::Clone(parseYamlText(readTextFile(path), path, depth + 1));
  if (!merged.IsMap())
    throw ConfigError(path + ": (top level): expected a map (base of " + source + ")");
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    if (key != "base") merged[key] = kv.second;
  }
  return merged;
}

}  // namespace pmfbc_motion
