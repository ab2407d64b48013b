#pragma once
// Parsing each configuration file once while many variants of one scenario are checked (a
// sweep's episodes share their base scenario and its camera, tag and vision files).

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <typeinfo>
#include <utility>

namespace vfg {

/// While one is alive on a thread, ConfigNode::LoadFile on that thread reads and parses each
/// file once: LoadFile(file) hands out the parsed tree again (read-only), and
/// LoadFile(file, overrides) a copy of it with the overrides applied. Such a copy has no lines
/// (yaml-cpp copies no marks), so its error messages name line 1: use the cache to decide whether
/// variants are valid, and load a variant that is not again without it for its message. The
/// files must not change while it lives. One per thread at a time. cosim::LoadScenario under a
/// cache also reads each part of a scenario once per distinct overrides of that part (the places
/// it records for later errors may then name another variant's override of the same text).
class ConfigFileCache {
 public:
  ConfigFileCache();
  ~ConfigFileCache();
  ConfigFileCache(const ConfigFileCache&) = delete;
  ConfigFileCache& operator=(const ConfigFileCache&) = delete;

  /// The cache alive on this thread, or null.
  static ConfigFileCache* Active();
  /// The parsed, checked root of `file` as named, or null.
  const YAML::Node* Find(const std::string& file) const;
  void Add(const std::string& file, const YAML::Node& root) { trees_.emplace(file, root); }
  /// An override's value as parsed and checked before, or null; RememberValue stores one.
  const YAML::Node* FindValue(const std::string& text) const;
  void RememberValue(const std::string& text, const YAML::Node& value) {
    values_.emplace(text, value);
  }

  /// A result remembered under `key` (one that depends on more than a file, e.g. a section of a
  /// scenario under given overrides), or null.
  std::shared_ptr<const void> FindResult(const std::string& key) const {
    const auto it = results_.find(key);
    return it == results_.end() ? nullptr : it->second;
  }
  void RememberResult(const std::string& key, std::shared_ptr<const void> value) {
    results_.emplace(key, std::move(value));
  }

  /// `load(file)`, once per file and type while a cache lives on this thread (a camera model, a
  /// tag layout, a vision file: what they hold depends on the file alone); without a cache,
  /// simply `load(file)`. A load that throws is not remembered.
  template <class T, class Load>
  static T Memo(const std::filesystem::path& file, const Load& load) {
    ConfigFileCache* cache = Active();
    if (cache == nullptr) return load(file);
    const std::string key = std::string(typeid(T).name()) + '\n' + file.string();
    if (const auto it = cache->results_.find(key); it != cache->results_.end())
      return *std::static_pointer_cast<const T>(it->second);
    const auto value = std::make_shared<const T>(load(file));
    cache->results_.emplace(key, value);
    return *value;
  }

 private:
  std::map<std::string, YAML::Node> trees_;
  std::map<std::string, YAML::Node> values_;  // override value text -> parsed
  // Type and file -> Memo's result; keys of FindResult/RememberResult.
  std::map<std::string, std::shared_ptr<const void>> results_;
};

}  // namespace vfg
