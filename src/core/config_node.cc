#include "core/config_node.h"

#include <fmt/format.h>
#include <yaml-cpp/depthguard.h>

#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>
#include <vector>

#include "core/config_file_cache.h"

namespace vfg {

ConfigError::ConfigError(const std::string& file, int line, const std::string& key,
                         const std::string& reason)
    : Error(fmt::format("{}{}: {}{}", file, line > 0 ? fmt::format(":{}", line) : "",
                        key.empty() ? "" : fmt::format("key '{}': ", key), reason)),
      file_(file),
      line_(line),
      key_(key),
      reason_(reason) {}

ConfigError::ConfigError(const std::string& file, const std::string& key, const std::string& reason,
                         const std::string& assignment, const std::string& origin)
    : Error(fmt::format("{}: key '{}' (set by override '{}' from {}): {}", file, key, assignment,
                        origin, reason)),
      file_(file),
      line_(0),
      key_(key),
      reason_(reason),
      override_assignment_(assignment) {}

std::string FormatNumber(double value) { return fmt::format("{:.6g}", value); }

namespace {

int MarkLine(const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  return mark.line >= 0 ? mark.line + 1 : 0;
}

// Refuses non-scalar mapping keys, keys given twice in one mapping and nesting deeper than
// kMaxConfigDepth, naming the lines and the key path (`path` is the node's).
void CheckStructure(const YAML::Node& node, const std::string& origin, int depth,
                    const std::string& path = "") {
  if (depth > kMaxConfigDepth)
    throw ConfigError(origin, MarkLine(node), path,
                      fmt::format("nested deeper than {} levels", kMaxConfigDepth));
  if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i)
      CheckStructure(node[i], origin, depth + 1, fmt::format("{}[{}]", path, i));
    return;
  }
  if (!node.IsMap()) return;
  std::map<std::string, int> lines;
  for (const auto& entry : node) {
    if (!entry.first.IsScalar())
      throw ConfigError(origin, MarkLine(entry.first), "",
                        "a mapping key must be a plain name, not a list or a mapping");
    const std::string key = entry.first.Scalar();
    const std::string key_path = path.empty() ? key : fmt::format("{}.{}", path, key);
    const auto [it, fresh] = lines.emplace(key, MarkLine(entry.first));
    if (!fresh)
      throw ConfigError(origin, MarkLine(entry.first), key_path,
                        fmt::format("given twice, on line {} and on line {} (keep one)", it->second,
                                    MarkLine(entry.first)));
    CheckStructure(entry.second, origin, depth + 1, key_path);
  }
}

// YAML::Load with the depth-limit exception turned into a clear reason; other parse errors
// propagate as YAML::Exception.
YAML::Node ParseYaml(const std::string& text, const std::string& origin) {
  try {
    return YAML::Load(text);
  } catch (const YAML::DeepRecursion& e) {
    throw ConfigError(origin, e.mark.line >= 0 ? e.mark.line + 1 : 0, "",
                      fmt::format("not valid YAML: nested too deeply (vfgrasp files nest at most "
                                  "{} levels)",
                                  kMaxConfigDepth));
  }
}

std::string Describe(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "nothing";
  if (node.IsScalar()) return fmt::format("'{}'", node.Scalar());
  if (node.IsSequence()) return fmt::format("a list of {}", node.size());
  return "a mapping";
}

// "name" or "name[i]" (one or more indices) of one part of an override's key path.
struct KeyPart {
  std::string name;
  std::vector<std::size_t> indices;
};

// The part of `text` ("name" or "name[2]"); nullopt if its brackets are malformed.
std::optional<KeyPart> ParseKeyPart(const std::string& text) {
  KeyPart part;
  const std::size_t open = text.find('[');
  part.name = text.substr(0, open);
  for (std::size_t at = open; at != std::string::npos && at < text.size();) {
    const std::size_t close = text.find(']', at);
    if (text[at] != '[' || close == std::string::npos || close == at + 1 || close - at > 7)
      return std::nullopt;
    const std::string digits = text.substr(at + 1, close - at - 1);
    if (digits.find_first_not_of("0123456789") != std::string::npos) return std::nullopt;
    part.indices.push_back(std::stoul(digits));
    at = close + 1;
  }
  return part;
}

// Whether a scalar could be a file name: a string that YAML would not read as a number or a bool.
bool NamesAFile(const YAML::Node& node) {
  if (!node.IsScalar()) return false;
  double number = 0.0;
  bool flag = false;
  return !YAML::convert<double>::decode(node, number) && !YAML::convert<bool>::decode(node, flag);
}

// Sets the key path `path` ("a.b.c", "cameras[1].role") of `root` to `value`: mappings along
// the way are created, list items must exist (an override changes an item, it adds none), a file
// name along the way becomes `{file: NAME}` (`estimation.vision.pose.x` over `vision: FILE`).
// (Nodes are only ever appended to `chain`: assigning one YAML::Node to another would change
// the tree.)
template <typename Fail>
void SetOverride(const YAML::Node& root, const std::string& path, const YAML::Node& value,
                 const Fail& fail) {
  std::vector<YAML::Node> chain = {root};
  for (std::size_t start = 0;;) {
    const std::size_t dot = path.find('.', start);
    const std::string text = path.substr(start, dot == std::string::npos ? dot : dot - start);
    const std::optional<KeyPart> part = ParseKeyPart(text);
    if (part && part->name.empty()) throw fail("has an empty key");
    if (!part) throw fail(fmt::format("'{}' is not NAME or NAME[INDEX]", text));
    const bool last = dot == std::string::npos;
    if (last && part->indices.empty()) {
      chain.back()[part->name] = value;
      return;
    }
    std::string shown = part->name;
    YAML::Node parent = chain.back();
    if (!parent[part->name].IsDefined() || parent[part->name].IsNull()) {
      if (!part->indices.empty())
        throw fail(fmt::format("'{}' is not a list here, so '{}[{}]' names nothing", shown, shown,
                               part->indices[0]));
      parent[part->name] = YAML::Node(YAML::NodeType::Map);
    }
    chain.push_back(parent[part->name]);
    for (std::size_t k = 0; k < part->indices.size(); ++k) {
      const std::size_t i = part->indices[k];
      YAML::Node list = chain.back();
      if (!list.IsSequence())
        throw fail(
            fmt::format("'{}' is not a list here, so '{}[{}]' names nothing", shown, shown, i));
      if (i >= list.size())
        throw fail(fmt::format(
            "'{}' has {} items (from 0): '{}[{}]' does not exist (an override changes a list "
            "item; to add one, override the whole list '{}')",
            shown, list.size(), shown, i, shown));
      shown = fmt::format("{}[{}]", shown, i);
      if (last && k + 1 == part->indices.size()) {
        list[i] = value;
        return;
      }
      chain.push_back(list[i]);
    }
    if (part->indices.empty() && NamesAFile(chain.back())) {
      // `key: FILE` on the way stands for `key: {file: FILE}` (a section over a file).
      YAML::Node over_file(YAML::NodeType::Map);
      over_file["file"] = chain.back().Scalar();
      chain.pop_back();
      parent[part->name] = over_file;
      chain.push_back(parent[part->name]);
    }
    if (!chain.back().IsMap()) throw fail(fmt::format("'{}' is not a mapping", shown));
    start = dot + 1;
  }
}

}  // namespace

ConfigNode::ConfigNode(YAML::Node node, std::shared_ptr<const std::string> file, std::string path)
    : node_(std::move(node)),
      file_(std::move(file)),
      path_(std::move(path)),
      used_(std::make_shared<std::set<std::string>>()) {}

std::string RegularFileProblem(const std::filesystem::path& file) {
  std::error_code ec;
  const std::filesystem::file_status status = std::filesystem::status(file, ec);
  if (ec == std::errc::too_many_symbolic_link_levels)
    return "goes through a symbolic link that leads round in a loop";
  if (ec && ec != std::errc::no_such_file_or_directory)
    return fmt::format("cannot be read: {}", ec.message());
  if (ec || !std::filesystem::exists(status)) return "file does not exist";
  if (std::filesystem::is_directory(status)) return "is a directory, not a file";
  if (!std::filesystem::is_regular_file(status))
    return "is not a regular file (a device, pipe or socket)";
  const std::uintmax_t size = std::filesystem::file_size(file, ec);
  if (ec) return fmt::format("cannot be read: {}", ec.message());
  if (size > kMaxConfigFileBytes)
    return fmt::format("is {} bytes, larger than the {} bytes a vfgrasp file may have", size,
                       kMaxConfigFileBytes);
  return "";
}

namespace {
ConfigNode ParseFile(const std::filesystem::path& file) {
  const std::string name = file.string();
  if (const std::string problem = RegularFileProblem(file); !problem.empty())
    throw ConfigError(name, 0, "", problem);
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ConfigError(name, 0, "", "file cannot be read");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw ConfigError(name, 0, "", "file cannot be read");
  return ConfigNode::LoadString(text, name);
}

thread_local ConfigFileCache* active_cache = nullptr;
}  // namespace

ConfigFileCache::ConfigFileCache() {
  if (active_cache != nullptr) throw Error("internal error: a second ConfigFileCache on a thread");
  active_cache = this;
}

ConfigFileCache::~ConfigFileCache() { active_cache = nullptr; }

ConfigFileCache* ConfigFileCache::Active() { return active_cache; }

const YAML::Node* ConfigFileCache::Find(const std::string& file) const {
  const auto it = trees_.find(file);
  return it == trees_.end() ? nullptr : &it->second;
}

const YAML::Node* ConfigFileCache::FindValue(const std::string& text) const {
  const auto it = values_.find(text);
  return it == values_.end() ? nullptr : &it->second;
}

// The file's parsed root: from the thread's ConfigFileCache if there is one (shared: read only).
ConfigNode ConfigNode::LoadFile(const std::filesystem::path& file) {
  ConfigFileCache* cache = ConfigFileCache::Active();
  if (cache == nullptr) return ParseFile(file);
  const std::string name = file.string();
  if (const YAML::Node* tree = cache->Find(name))
    return ConfigNode(*tree, std::make_shared<const std::string>(name), "");
  ConfigNode root = ParseFile(file);
  cache->Add(name, root.node_);
  return root;
}

ConfigNode ConfigNode::LoadString(const std::string& text, const std::string& origin) {
  YAML::Node root;
  try {
    root = ParseYaml(text, origin);
  } catch (const YAML::Exception& e) {
    throw ConfigError(origin, e.mark.line >= 0 ? e.mark.line + 1 : 0, "",
                      fmt::format("not valid YAML: {}", e.msg));
  }
  if (!root.IsMap())
    throw ConfigError(origin, 0, "",
                      root.IsNull() ? "the file is empty: expected a YAML mapping at the top level"
                                    : "expected a YAML mapping at the top level");
  CheckStructure(root, origin, 0);
  return ConfigNode(root, std::make_shared<const std::string>(origin), "");
}

ConfigNode ConfigNode::LoadFile(const std::filesystem::path& file,
                                const std::vector<std::string>& overrides) {
  std::vector<ConfigOverride> given;
  for (const std::string& o : overrides) given.push_back({o, "--set"});
  return LoadFile(file, given);
}

ConfigNode ConfigNode::LoadFile(const std::filesystem::path& file,
                                const std::vector<ConfigOverride>& overrides) {
  // Its own tree, which the overrides change: parsed, or a copy of the cached one.
  ConfigFileCache* cache = ConfigFileCache::Active();
  const YAML::Node* cached = cache ? cache->Find(file.string()) : nullptr;
  ConfigNode root = cached ? ConfigNode(YAML::Clone(*cached),
                                        std::make_shared<const std::string>(file.string()), "")
                           : ParseFile(file);
  auto set_by = std::make_shared<std::map<std::string, ConfigOverride>>();
  for (const ConfigOverride& given : overrides) {
    const std::string& o = given.assignment;
    const std::size_t eq = o.find('=');
    if (eq == std::string::npos || eq == 0)
      throw ConfigError(file.string(), 0, "",
                        fmt::format("override '{}' (from {}) is not KEY=VALUE", o, given.origin));
    const std::string path = o.substr(0, eq);
    YAML::Node value;
    try {
      // A value parsed before under the cache is copied (later overrides may change the copy).
      const std::string text = o.substr(eq + 1);
      if (const YAML::Node* parsed = cache ? cache->FindValue(text) : nullptr) {
        value = YAML::Clone(*parsed);
      } else {
        value = ParseYaml(text, file.string());
        CheckStructure(value, file.string(), 1);
        if (cache) cache->RememberValue(text, YAML::Clone(value));
      }
    } catch (const YAML::Exception& e) {
      throw ConfigError(file.string(), path, fmt::format("the value is not YAML: {}", e.msg), o,
                        given.origin);
    } catch (const ConfigError& e) {
      throw ConfigError(file.string(), path, e.reason(), o, given.origin);
    }
    if (value.IsNull())
      throw ConfigError(file.string(), path,
                        "has no value (null or empty); give a value, or leave the override out to "
                        "keep the file's",
                        o, given.origin);
    (*set_by)[path] = given;
    SetOverride(root.node_, path, value, [&](const std::string& reason) {
      return ConfigError(file.string(), path, reason, o, given.origin);
    });
  }
  root.overrides_ = set_by;
  return root;
}

std::filesystem::path ConfigNode::Directory() const {
  return std::filesystem::path(*file_).parent_path();
}

int ConfigNode::line() const { return MarkLine(node_); }

std::string ConfigNode::Where(std::string_view key) const {
  return fmt::format("{}:{}", *file_, LineOf(key));
}

bool ConfigNode::Has(std::string_view key) const {
  const YAML::Node value = node_[std::string(key)];
  if (!value.IsDefined()) return false;
  if (value.IsNull()) {
    used_->insert(std::string(key));
    Fail(key, "has no value (null or empty); give a value, or delete the key to use the default");
  }
  return true;
}

YAML::Node ConfigNode::Raw(std::string_view key) const {
  used_->insert(std::string(key));
  const YAML::Node value = node_[std::string(key)];
  if (!value.IsDefined()) Fail(key, "required key is missing");
  if (value.IsNull()) Fail(key, "has no value (null or empty); a value is required");
  return value;
}

std::string ConfigNode::KeyPath(std::string_view key) const {
  return path_.empty() ? std::string(key) : fmt::format("{}.{}", path_, key);
}

int ConfigNode::LineOf(std::string_view key) const {
  // The key's own line (an empty value's mark would be the next line's).
  if (node_.IsMap())
    for (const auto& entry : node_)
      if (entry.first.IsScalar() && entry.first.Scalar() == key) return MarkLine(entry.first);
  return MarkLine(node_);
}

bool ConfigNode::SetByOverride(std::string_view key) const {
  if (!overrides_) return false;
  const std::string path = KeyPath(key);
  for (const auto& [set, o] : *overrides_)
    if (set.rfind(path, 0) == 0 &&
        (set.size() == path.size() || set[path.size()] == '.' || set[path.size()] == '['))
      return true;
  return false;
}

const ConfigOverride* ConfigNode::OverrideOf(const std::string& key_path) const {
  if (!overrides_) return nullptr;
  // The key itself, then each parent (an override may set a whole mapping).
  for (std::string p = key_path;;) {
    if (auto it = overrides_->find(p); it != overrides_->end()) return &it->second;
    const std::size_t cut = p.find_last_of(".[");
    if (cut == std::string::npos) return nullptr;
    p.resize(cut);
  }
}

ConfigError ConfigPlace::Error(const std::string& reason) const {
  if (!assignment.empty()) return ConfigError(file, key, reason, assignment, origin);
  return ConfigError(file, line, key, reason);
}

ConfigPlace ConfigNode::Place(std::string_view key) const {
  ConfigPlace place{*file_, LineOf(key), KeyPath(key), "", ""};
  if (const ConfigOverride* o = OverrideOf(place.key)) {
    place.assignment = o->assignment;
    place.origin = o->origin;
  }
  return place;
}

void ConfigNode::FailAt(int line, const std::string& key_path, const std::string& reason) const {
  if (const ConfigOverride* o = OverrideOf(key_path))
    throw ConfigError(*file_, key_path, reason, o->assignment, o->origin);
  throw ConfigError(*file_, line, key_path, reason);
}

void ConfigNode::Fail(std::string_view key, const std::string& reason) const {
  FailAt(LineOf(key), KeyPath(key), reason);
}

template <>
double ConfigNode::Get<double>(std::string_view key) const {
  const YAML::Node v = Raw(key);
  double value = 0.0;
  if (!v.IsScalar() || !YAML::convert<double>::decode(v, value))
    Fail(key, fmt::format("expected a number, got {}", Describe(v)));
  if (!std::isfinite(value)) Fail(key, fmt::format("expected a finite number, got {}", v.Scalar()));
  return value;
}

template <>
std::int64_t ConfigNode::Get<std::int64_t>(std::string_view key) const {
  const YAML::Node v = Raw(key);
  long long value = 0;
  if (!v.IsScalar() || !YAML::convert<long long>::decode(v, value))
    Fail(key, fmt::format("expected an integer, got {}", Describe(v)));
  return value;
}

template <>
int ConfigNode::Get<int>(std::string_view key) const {
  const std::int64_t value = Get<std::int64_t>(key);
  if (value < -2147483647 || value > 2147483647) Fail(key, "integer out of range");
  return static_cast<int>(value);
}

template <>
bool ConfigNode::Get<bool>(std::string_view key) const {
  const YAML::Node v = Raw(key);
  bool value = false;
  if (!v.IsScalar() || !YAML::convert<bool>::decode(v, value))
    Fail(key, fmt::format("expected true or false, got {}", Describe(v)));
  return value;
}

template <>
std::string ConfigNode::Get<std::string>(std::string_view key) const {
  const YAML::Node v = Raw(key);
  if (!v.IsScalar()) Fail(key, fmt::format("expected a string, got {}", Describe(v)));
  return v.Scalar();
}

template <>
std::vector<double> ConfigNode::Get<std::vector<double>>(std::string_view key) const {
  const YAML::Node v = Raw(key);
  if (!v.IsSequence()) Fail(key, fmt::format("expected a list of numbers, got {}", Describe(v)));
  std::vector<double> out;
  for (std::size_t i = 0; i < v.size(); ++i) {
    double x = 0.0;
    if (!v[i].IsScalar() || !YAML::convert<double>::decode(v[i], x) || !std::isfinite(x))
      Fail(key, fmt::format("element {} is not a finite number: {}", i, Describe(v[i])));
    out.push_back(x);
  }
  return out;
}

template <>
std::vector<std::string> ConfigNode::Get<std::vector<std::string>>(std::string_view key) const {
  const YAML::Node v = Raw(key);
  if (!v.IsSequence()) Fail(key, fmt::format("expected a list of strings, got {}", Describe(v)));
  std::vector<std::string> out;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!v[i].IsScalar()) Fail(key, fmt::format("element {} is not a string", i));
    out.push_back(v[i].Scalar());
  }
  return out;
}

template <>
Eigen::Vector3d ConfigNode::Get<Eigen::Vector3d>(std::string_view key) const {
  const std::vector<double> v = Get<std::vector<double>>(key);
  if (v.size() != 3) Fail(key, fmt::format("expected 3 numbers, got {}", v.size()));
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

template <>
Eigen::Matrix3d ConfigNode::Get<Eigen::Matrix3d>(std::string_view key) const {
  const YAML::Node v = Raw(key);
  if (!v.IsSequence() || v.size() != 3)
    Fail(key, fmt::format("expected 3 rows of 3 numbers, got {}", Describe(v)));
  Eigen::Matrix3d M;
  for (int r = 0; r < 3; ++r) {
    if (!v[r].IsSequence() || v[r].size() != 3)
      Fail(key, fmt::format("row {} must have 3 numbers, got {}", r, Describe(v[r])));
    for (int c = 0; c < 3; ++c) {
      double x = 0.0;
      if (!YAML::convert<double>::decode(v[r][c], x) || !std::isfinite(x))
        Fail(key, fmt::format("element ({}, {}) is not a finite number", r, c));
      M(r, c) = x;
    }
  }
  return M;
}

ConfigNode ConfigNode::Child(std::string_view key) const {
  const YAML::Node v = Raw(key);
  if (!v.IsMap()) Fail(key, fmt::format("expected a mapping, got {}", Describe(v)));
  ConfigNode child(v, file_, KeyPath(key));
  child.overrides_ = overrides_;
  return child;
}

std::optional<ConfigNode> ConfigNode::MaybeChild(std::string_view key) const {
  if (!Has(key)) {
    used_->insert(std::string(key));
    return std::nullopt;
  }
  return Child(key);
}

std::vector<ConfigNode> ConfigNode::Children(std::string_view key) const {
  const YAML::Node v = Raw(key);
  if (!v.IsSequence()) Fail(key, fmt::format("expected a list, got {}", Describe(v)));
  std::vector<ConfigNode> out;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const std::string element = fmt::format("{}[{}]", key, i);
    if (!v[i].IsMap()) Fail(key, fmt::format("element {} must be a mapping", i));
    out.push_back(ConfigNode(v[i], file_, KeyPath(element)));
    out.back().overrides_ = overrides_;
  }
  return out;
}

double ConfigNode::GetSeconds(std::string_view key, double min_s) const {
  const double value = Get<double>(key);
  if (value < min_s || value > kMaxConfigSeconds)
    Fail(key, fmt::format("{} s is outside [{}, {}] s", FormatNumber(value), FormatNumber(min_s),
                          FormatNumber(kMaxConfigSeconds)));
  return value;
}

double ConfigNode::GetSeconds(std::string_view key, double fallback, double min_s) const {
  return Has(key) ? GetSeconds(key, min_s) : fallback;
}

std::filesystem::path ConfigNode::GetExistingFile(std::string_view key) const {
  const std::string raw = Get<std::string>(key);
  if (raw.empty()) Fail(key, "is empty; expected the path of a file");
  const std::filesystem::path path(raw);
  const std::filesystem::path resolved = path.is_absolute() ? path : Directory() / path;
  if (const std::string problem = RegularFileProblem(resolved); !problem.empty())
    Fail(key, fmt::format("'{}' {}", resolved.string(), problem));
  return resolved;
}

std::vector<std::string> ConfigNode::Keys() const {
  std::vector<std::string> keys;
  for (const auto& entry : node_) keys.push_back(entry.first.Scalar());
  return keys;
}

YAML::Node ConfigNode::GetRaw(std::string_view key) const { return Raw(key); }

std::string ConfigNode::ToFlowYaml(const YAML::Node& node) {
  YAML::Emitter out;
  out << YAML::Flow << node;
  return out.c_str();
}

void ConfigNode::Finish() const {
  for (const auto& entry : node_) {
    const std::string key = entry.first.Scalar();
    if (used_->count(key) == 0)
      FailAt(MarkLine(entry.first), KeyPath(key),
             "unknown key (check its spelling and the documented fields)");
  }
}

}  // namespace vfg
