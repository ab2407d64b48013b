#pragma once
// Strict reading of YAML configuration files into structs.
//
// A ConfigNode wraps one YAML mapping together with the file it came from and its key path.
// Every Get() marks a key as used; Finish() then rejects any key that was not used, so that a
// typo is an error instead of a silent default. All errors are ConfigError with file and line.
//
// Refused when a file is loaded: a path that is not a regular file or is larger than
// kMaxConfigFileBytes, YAML that does not parse or nests deeper than kMaxConfigDepth, a mapping
// key that is not a plain scalar, and a key given twice in one mapping (both lines named). A key
// present with a null or empty value is an error when read ("has no value"), not a default.

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "core/enum_names.h"
#include "core/error.h"

namespace vfg {

/// Largest configuration file read [bytes].
inline constexpr std::uintmax_t kMaxConfigFileBytes = 16u << 20;
/// Deepest nesting of mappings and lists accepted in a configuration file.
inline constexpr int kMaxConfigDepth = 64;
/// Largest magnitude of a time or duration field [s] (about 11.6 days): far above any run, far
/// below what integer microseconds can hold.
inline constexpr double kMaxConfigSeconds = 1e6;

/// One "a.b.c=value" override and where it was given (for error messages), e.g. "--set" or
/// "dataset.yaml:12".
struct ConfigOverride {
  std::string assignment;
  std::string origin = "--set";
};

/// Where a key's value was given, to name it in an error found after loading (a check against a
/// model loaded later).
struct ConfigPlace {
  std::string file;
  int line = 0;
  std::string key;         ///< the key path, e.g. "cameras[1].mount.link"
  std::string assignment;  ///< the override that set it, if any, and where that was given
  std::string origin;
  /// The ConfigError that ConfigNode::Fail at this place would throw.
  ConfigError Error(const std::string& reason) const;
};

class ConfigNode {
 public:
  /// Parses `file`; throws ConfigError if it is missing, unreadable, not YAML or not a mapping.
  static ConfigNode LoadFile(const std::filesystem::path& file);

  /// Parses YAML text (tests and embedded defaults); `origin` names it in error messages.
  static ConfigNode LoadString(const std::string& text, const std::string& origin);

  /// Like LoadFile, then applies overrides "a.b.c=value" (value parsed as YAML), each replacing
  /// or adding that key. A malformed override is a ConfigError naming it; so is any later error
  /// about a key an override set (unknown key, bad value), with the override's origin.
  static ConfigNode LoadFile(const std::filesystem::path& file,
                             const std::vector<ConfigOverride>& overrides);
  /// The same with overrides from the command line (origin "--set").
  static ConfigNode LoadFile(const std::filesystem::path& file,
                             const std::vector<std::string>& overrides);

  /// The file this node came from, and its directory (for resolving relative paths).
  const std::string& file() const { return *file_; }
  std::filesystem::path Directory() const;
  /// Key path of this node ("" for the root), e.g. "controller.gains".
  const std::string& path() const { return path_; }
  /// 1-based line of this node in its file (0 if unknown).
  int line() const;
  /// "FILE:LINE" of `key` (of this node if the key is absent), for naming where a value came from.
  std::string Where(std::string_view key) const;

  /// True if `key` is present with a value. A key present with a null or empty value is a
  /// ConfigError ("has no value"): it is neither a value nor the default.
  bool Has(std::string_view key) const;

  /// Required value; throws ConfigError if missing or of the wrong type.
  template <typename T>
  T Get(std::string_view key) const;
  /// Optional value with a default.
  template <typename T>
  T Get(std::string_view key, const T& fallback) const {
    return Has(key) ? Get<T>(key) : fallback;
  }
  /// Optional value without a default.
  template <typename T>
  std::optional<T> Maybe(std::string_view key) const {
    if (!Has(key)) return std::nullopt;
    return Get<T>(key);
  }

  /// Required nested mapping.
  ConfigNode Child(std::string_view key) const;
  /// Optional nested mapping.
  std::optional<ConfigNode> MaybeChild(std::string_view key) const;
  /// Required sequence of mappings.
  std::vector<ConfigNode> Children(std::string_view key) const;

  /// The keys of this mapping, in file order (for mappings whose keys are data, like a sweep's
  /// parameter names).
  std::vector<std::string> Keys() const;
  /// The raw YAML value of a required key (marks it used).
  YAML::Node GetRaw(std::string_view key) const;
  /// A YAML value written back in flow style ("[1, 2]", "paper", "{a: 1}").
  static std::string ToFlowYaml(const YAML::Node& node);

  /// An enum given by its name (core/enum_names.h), optional with a default.
  template <typename E>
  E GetEnum(std::string_view key, E fallback) const {
    if (!Has(key)) return fallback;
    const std::string name = Get<std::string>(key);
    if (const std::optional<E> e = ParseEnum<E>(name)) return *e;
    Fail(key, "must be one of " + EnumNameList<E>() + ", got '" + name + "'");
  }

  /// A duration or time [s] in [min_s, kMaxConfigSeconds] (optional with a default).
  double GetSeconds(std::string_view key, double min_s = 0.0) const;
  double GetSeconds(std::string_view key, double fallback, double min_s) const;

  /// Whether `key` of this node, or a key below it, was given by an override ("a.b=value").
  bool SetByOverride(std::string_view key) const;
  /// Marks `key` as read without reading it (a section another one replaces).
  void Skip(std::string_view key) const { used_->insert(std::string(key)); }

  /// A file named by a path value, resolved relative to this file's directory; must be a
  /// regular file of at most kMaxConfigFileBytes.
  std::filesystem::path GetExistingFile(std::string_view key) const;

  /// Throws ConfigError for the first key that no Get/Child call has used.
  void Finish() const;

  /// Where `key` (of this node) was given, for an error found later.
  ConfigPlace Place(std::string_view key) const;

  /// Throws ConfigError naming `key` (with its line if present) and `reason`.
  [[noreturn]] void Fail(std::string_view key, const std::string& reason) const;
  /// Fail(key, reason) unless `condition` holds.
  void Require(bool condition, std::string_view key, const std::string& reason) const {
    if (!condition) Fail(key, reason);
  }

  /// The raw YAML node (for copying the resolved config into a manifest).
  const YAML::Node& yaml() const { return node_; }

 private:
  ConfigNode(YAML::Node node, std::shared_ptr<const std::string> file, std::string path);
  YAML::Node Raw(std::string_view key) const;
  std::string KeyPath(std::string_view key) const;
  int LineOf(std::string_view key) const;

  // The override that set the key path `key_path` or one of its parents, if any.
  const ConfigOverride* OverrideOf(const std::string& key_path) const;
  [[noreturn]] void FailAt(int line, const std::string& key_path, const std::string& reason) const;

  YAML::Node node_;
  std::shared_ptr<const std::string> file_;
  std::string path_;
  std::shared_ptr<std::set<std::string>> used_;
  // Key path -> the override that set it (shared by every node of one file).
  std::shared_ptr<const std::map<std::string, ConfigOverride>> overrides_;
};

/// Checks that `file` is a regular file of at most kMaxConfigFileBytes; returns the reason it
/// is not, or an empty string.
std::string RegularFileProblem(const std::filesystem::path& file);

template <>
double ConfigNode::Get<double>(std::string_view key) const;
template <>
int ConfigNode::Get<int>(std::string_view key) const;
template <>
std::int64_t ConfigNode::Get<std::int64_t>(std::string_view key) const;
template <>
bool ConfigNode::Get<bool>(std::string_view key) const;
template <>
std::string ConfigNode::Get<std::string>(std::string_view key) const;
template <>
std::vector<double> ConfigNode::Get<std::vector<double>>(std::string_view key) const;
template <>
std::vector<std::string> ConfigNode::Get<std::vector<std::string>>(std::string_view key) const;
template <>
Eigen::Vector3d ConfigNode::Get<Eigen::Vector3d>(std::string_view key) const;
template <>
Eigen::Matrix3d ConfigNode::Get<Eigen::Matrix3d>(std::string_view key) const;

/// "value" formatted for error messages: numbers with enough digits to be recognisable.
std::string FormatNumber(double value);

}  // namespace vfg
