#include "core/config_node.h"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <sstream>

namespace vfg {

ConfigError::ConfigError(const std::string& file, int line, const std::string& key,
                         const std::string& reason)
    : Error(fmt::format("{}{}: {}{}", file, line > 0 ? fmt::format(":{}", line) : "",
                        key.empty() ? "" : fmt::format("key '{}': ", key), reason)),
      file_(file),
      line_(line),
      key_(key),
      reason_(reason) {}

std::string FormatNumber(double value) { return fmt::format("{:.6g}", value); }

namespace {

int MarkLine(const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  return mark.line >= 0 ? mark.line + 1 : 0;
}

std::string Describe(const YAML::Node& node) {
  if (!node.IsDefined() || node.IsNull()) return "nothing";
  if (node.IsScalar()) return fmt::format("'{}'", node.Scalar());
  if (node.IsSequence()) return fmt::format("a list of {}", node.size());
  return "a mapping";
}

}  // namespace

ConfigNode::ConfigNode(YAML::Node node, std::shared_ptr<const std::string> file, std::string path)
    : node_(std::move(node)),
      file_(std::move(file)),
      path_(std::move(path)),
      used_(std::make_shared<std::set<std::string>>()) {}

ConfigNode ConfigNode::LoadFile(const std::filesystem::path& file) {
  const std::string name = file.string();
  std::ifstream in(file);
  if (!std::filesystem::exists(file)) throw ConfigError(name, 0, "", "file does not exist");
  if (!in) throw ConfigError(name, 0, "", "file cannot be read");
  std::stringstream text;
  text << in.rdbuf();
  return LoadString(text.str(), name);
}

ConfigNode ConfigNode::LoadString(const std::string& text, const std::string& origin) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(origin, e.mark.line >= 0 ? e.mark.line + 1 : 0, "",
                      fmt::format("not valid YAML: {}", e.msg));
  }
  if (!root.IsMap()) throw ConfigError(origin, 0, "", "expected a YAML mapping at the top level");
  return ConfigNode(root, std::make_shared<const std::string>(origin), "");
}

ConfigNode ConfigNode::LoadFile(const std::filesystem::path& file,
                                const std::vector<std::string>& overrides) {
  ConfigNode root = LoadFile(file);
  for (const std::string& o : overrides) {
    const std::size_t eq = o.find('=');
    if (eq == std::string::npos || eq == 0)
      throw ConfigError(file.string(), 0, "", fmt::format("override '{}' is not KEY=VALUE", o));
    const std::string path = o.substr(0, eq);
    YAML::Node value;
    try {
      value = YAML::Load(o.substr(eq + 1));
    } catch (const YAML::Exception& e) {
      throw ConfigError(file.string(), 0, path, fmt::format("override value is not YAML: {}", e.msg));
    }
    // Walk (and create) the mappings along a.b.c, then set the last key.
    std::vector<YAML::Node> chain = {root.node_};
    std::size_t start = 0;
    while (true) {
      const std::size_t dot = path.find('.', start);
      const std::string key = path.substr(start, dot == std::string::npos ? dot : dot - start);
      if (key.empty()) throw ConfigError(file.string(), 0, path, "override has an empty key");
      if (dot == std::string::npos) {
        chain.back()[key] = value;
        break;
      }
      YAML::Node next = chain.back()[key];
      if (next.IsDefined() && !next.IsNull() && !next.IsMap())
        throw ConfigError(file.string(), 0, path,
                          fmt::format("override: '{}' is not a mapping", key));
      if (!next.IsDefined() || next.IsNull()) chain.back()[key] = YAML::Node(YAML::NodeType::Map);
      chain.push_back(chain.back()[key]);
      start = dot + 1;
    }
  }
  return root;
}

std::filesystem::path ConfigNode::Directory() const {
  return std::filesystem::path(*file_).parent_path();
}

int ConfigNode::line() const { return MarkLine(node_); }

bool ConfigNode::Has(std::string_view key) const {
  return node_[std::string(key)].IsDefined() && !node_[std::string(key)].IsNull();
}

YAML::Node ConfigNode::Raw(std::string_view key) const {
  used_->insert(std::string(key));
  const YAML::Node value = node_[std::string(key)];
  if (!value.IsDefined() || value.IsNull()) Fail(key, "required key is missing");
  return value;
}

std::string ConfigNode::KeyPath(std::string_view key) const {
  return path_.empty() ? std::string(key) : fmt::format("{}.{}", path_, key);
}

int ConfigNode::LineOf(std::string_view key) const {
  const YAML::Node value = node_[std::string(key)];
  return value.IsDefined() ? MarkLine(value) : MarkLine(node_);
}

void ConfigNode::Fail(std::string_view key, const std::string& reason) const {
  throw ConfigError(*file_, LineOf(key), KeyPath(key), reason);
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
  return ConfigNode(v, file_, KeyPath(key));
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
  }
  return out;
}

std::filesystem::path ConfigNode::GetExistingPath(std::string_view key) const {
  const std::filesystem::path raw = Get<std::string>(key);
  const std::filesystem::path resolved = raw.is_absolute() ? raw : Directory() / raw;
  if (!std::filesystem::exists(resolved))
    Fail(key, fmt::format("file '{}' does not exist", resolved.string()));
  return resolved;
}

std::vector<std::string> ConfigNode::Keys() const {
  std::vector<std::string> keys;
  for (const auto& entry : node_) keys.push_back(entry.first.as<std::string>());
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
    const std::string key = entry.first.as<std::string>();
    if (used_->count(key) == 0) {
      throw ConfigError(*file_, MarkLine(entry.first), KeyPath(key),
                        "unknown key (check its spelling and the documented fields)");
    }
  }
}

}  // namespace vfg
