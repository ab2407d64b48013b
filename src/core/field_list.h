#pragma once
// One list of fields per config struct. A struct writes its fields once,
//
//   struct Termination {
//     double position_tolerance_m = 0.005;
//     template <class Self, class Visitor>
//     static void Fields(Self& self, Visitor& v) {
//       v("position_tolerance_m", self.position_tolerance_m, Above(0, "m"));
//     }
//     void Check(FieldChecker& c) const;  // optional: rules across fields
//   };
//
// and every use walks that list: ReadFields (YAML -> struct, with FILE:LINE: key errors and
// unknown keys refused), ValidateFields (a struct built in code, errors naming the key path),
// FieldsToJson (core/field_json.h: the manifest's echo). `--set a.b=v` edits the YAML before it
// is read, so it reaches exactly the fields listed.
//
// Field types: double, int, std::int64_t, std::uint64_t, bool, std::string, Eigen::Vector3d,
// Eigen::Vector2d/2i, Eigen::Matrix3d, std::vector<std::string>, std::filesystem::path (an
// existing file), Interval/IntRange (core/interval.h: [lo, hi], the rule on both ends), enums
// with a name table (core/enum_names.h), Eigen::Isometry3d (a pose: {position, rotation} or
// {position, look_at, up}; echoed resolved, as `position` and `rotation` beside its siblings),
// nested structs with Fields of their own (Section) and lists of them (List).
//
// A struct fills what follows from the keys given (an image centre from the image size when no
// centre is given, a normal made unit) in `void Complete(const ConfigNode& given)`, called after
// its keys are read and before Check.

#include <fmt/format.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "core/config_node.h"
#include "core/enum_names.h"
#include "core/error.h"
#include "core/interval.h"
#include "core/time.h"

namespace vfg {

/// What one field's value must be: numeric bounds (inclusive or not, with a unit for messages),
/// read as seconds, required.
struct FieldRule {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false, hi_open = false;
  const char* unit = "";
  const char* note = "";  ///< appended to the reason in parentheses
  bool seconds = false;   ///< a time or duration (ConfigNode::GetSeconds)
  bool required = false;

  bool Admits(double v) const;
  /// "must be > 0 m", "must be in [1, 1000]", "must be in (0, 100000] Hz", ...
  std::string Reason() const;
  FieldRule Required() const {
    FieldRule r = *this;
    r.required = true;
    return r;
  }
  FieldRule Seconds() const {
    FieldRule r = *this;
    r.seconds = true;
    return r;
  }
  FieldRule Note(const char* text) const {
    FieldRule r = *this;
    r.note = text;
    return r;
  }
};

inline FieldRule NoRule() { return {}; }
inline FieldRule Above(double lo, const char* unit = "") {
  return {lo, FieldRule{}.hi, true, false, unit};
}
inline FieldRule AtLeast(double lo, const char* unit = "") {
  return {lo, FieldRule{}.hi, false, false, unit};
}
/// [lo, hi]
inline FieldRule Between(double lo, double hi, const char* unit = "") {
  return {lo, hi, false, false, unit};
}
/// (lo, hi]
inline FieldRule AboveUpTo(double lo, double hi, const char* unit = "") {
  return {lo, hi, true, false, unit};
}

/// Receives the outcome of rules that span fields (a struct's Check).
class FieldChecker {
 public:
  virtual ~FieldChecker() = default;
  /// Reports `reason` for `key` unless `condition` holds.
  virtual void Require(bool condition, std::string_view key, const std::string& reason) = 0;
};

namespace fields_detail {

template <class T>
constexpr bool kIsNumber = std::is_arithmetic_v<T> && !std::is_same_v<T, bool>;
// Fixed-size Eigen vectors: the rule applies to each entry.
template <class T>
constexpr bool kIsVector =
    std::is_same_v<T, Eigen::Vector3d> || std::is_same_v<T, Eigen::Vector3f> ||
    std::is_same_v<T, Eigen::Vector2d> || std::is_same_v<T, Eigen::Vector2i>;
template <class T>
constexpr bool kIsOptional = false;
template <class T>
constexpr bool kIsOptional<std::optional<T>> = true;
template <class T>
constexpr bool kIsRange = std::is_same_v<T, Interval> || std::is_same_v<T, IntRange>;

// Why a range breaks its rule (lo > hi, or an end outside it); empty if it keeps it.
template <class T>
std::string RangeProblem(const Range<T>& r, const FieldRule& rule) {
  if (r.lo > r.hi) return "needs lo <= hi";
  if (!rule.Admits(static_cast<double>(r.lo)) || !rule.Admits(static_cast<double>(r.hi)))
    return "both ends " + rule.Reason();
  return "";
}

// Two numbers of a YAML list [a, b]; whole numbers if `whole`.
std::vector<double> ReadPair(const ConfigNode& node, const char* key, bool whole);
// A pose mapping: `position` and either `rotation` (3x3, columns the frame's axes) or `look_at`
// (+ `up`, default +z: LookAt of core/rotation.h).
Eigen::Isometry3d ReadPose(const ConfigNode& node);
// Why `X` is not a pose (its rotation part not a rotation matrix), or "".
std::string PoseProblem(const Eigen::Isometry3d& X);

template <class T>
bool EntriesAdmitted(const T& v, const FieldRule& rule) {
  for (Eigen::Index i = 0; i < v.size(); ++i)
    if (!rule.Admits(static_cast<double>(v[i]))) return false;
  return true;
}

template <class S>
concept HasCheck = requires(const S& s, FieldChecker& c) {
  s.Check(c);
};
template <class S>
concept HasComplete = requires(S& s, const ConfigNode& node) {
  s.Complete(node);
};

// Reads each listed field present in a node (and insists on the required ones).
class Reader {
 public:
  explicit Reader(const ConfigNode& node) : node_(node) {}

  template <class T>
  void operator()(const char* key, T& value, const FieldRule& rule = {}) {
    if (!rule.required && !node_.Has(key)) return;
    if constexpr (kIsOptional<T>) {
      (*this)(key, value.emplace(), rule);
    } else if constexpr (std::is_enum_v<T>) {
      value = node_.GetEnum(key, value);
    } else if constexpr (std::is_same_v<T, std::filesystem::path>) {
      value = node_.GetExistingFile(key);
    } else if constexpr (std::is_same_v<T, std::uint64_t>) {
      value = static_cast<std::uint64_t>(node_.Get<std::int64_t>(key));
    } else if constexpr (std::is_same_v<T, double>) {
      value = rule.seconds ? node_.GetSeconds(key, 0.0) : node_.Get<double>(key);
    } else if constexpr (std::is_same_v<T, float>) {
      value = static_cast<float>(node_.Get<double>(key));
    } else if constexpr (std::is_same_v<T, Eigen::Vector3f>) {
      value = node_.Get<Eigen::Vector3d>(key).cast<float>();
    } else if constexpr (std::is_same_v<T, Eigen::Vector2d>) {
      const std::vector<double> v = ReadPair(node_, key, false);
      value = Eigen::Vector2d(v[0], v[1]);
    } else if constexpr (std::is_same_v<T, Eigen::Vector2i>) {
      const std::vector<double> v = ReadPair(node_, key, true);
      value = Eigen::Vector2i(static_cast<int>(v[0]), static_cast<int>(v[1]));
    } else if constexpr (kIsRange<T>) {
      const std::vector<double> v = ReadPair(node_, key, std::is_same_v<T, IntRange>);
      value = {static_cast<decltype(value.lo)>(v[0]), static_cast<decltype(value.lo)>(v[1])};
    } else if constexpr (std::is_same_v<T, Eigen::Isometry3d>) {
      value = ReadPose(node_.Child(key));
    } else {
      value = node_.Get<T>(key);
    }
    if constexpr (kIsNumber<T>)
      if (!rule.Admits(static_cast<double>(value))) node_.Fail(key, rule.Reason());
    if constexpr (kIsVector<T>)
      if (!EntriesAdmitted(value, rule)) node_.Fail(key, "entries " + rule.Reason());
    if constexpr (kIsRange<T>)
      if (const std::string problem = RangeProblem(value, rule); !problem.empty())
        node_.Fail(key, problem);
  }

  /// A time given in seconds and kept in integer microseconds.
  void Microseconds(const char* key, std::int64_t& value_us, const FieldRule& rule = {}) {
    if (!rule.required && !node_.Has(key)) return;
    const double seconds = node_.GetSeconds(key, 0.0);
    if (!rule.Admits(seconds)) node_.Fail(key, rule.Reason());
    value_us = SecondsToUs(seconds);
  }

  /// A nested struct read from the mapping `key` (absent: left as it is, unless required).
  template <class S>
  void Section(const char* key, S& section, bool required = false);
  /// A list of nested structs read from the sequence `key` (absent: left as it is, unless
  /// required).
  template <class S>
  void List(const char* key, std::vector<S>& items, bool required = false);

 private:
  const ConfigNode& node_;
};

// Reports at the line of `key`; "a.b" names key b of the child mapping a, "a[2].b" key b of
// the third entry of the list a.
class NodeChecker final : public FieldChecker {
 public:
  explicit NodeChecker(const ConfigNode& node) : node_(node) {}
  void Require(bool condition, std::string_view key, const std::string& reason) override;

 private:
  const ConfigNode& node_;
};

// Checks each listed field of a struct built in code; errors name the key path.
class Validator {
 public:
  explicit Validator(std::string path) : path_(std::move(path)) {}

  template <class T>
  void operator()(const char* key, const T& value, const FieldRule& rule = {}) {
    if constexpr (kIsOptional<T>) {
      if (value)
        (*this)(key, *value, rule);
      else if (rule.required)
        Fail(key, "is required");
    } else if constexpr (kIsNumber<T>) {
      const double v = static_cast<double>(value);
      if (!rule.Admits(v)) Fail(key, fmt::format("= {}: {}", FormatNumber(v), rule.Reason()));
      if (rule.seconds && std::abs(v) > kMaxConfigSeconds)
        Fail(key, fmt::format("= {}: must be at most {} s", FormatNumber(v), kMaxConfigSeconds));
    } else if constexpr (kIsVector<T>) {
      if (!EntriesAdmitted(value, rule)) Fail(key, "entries " + rule.Reason());
    } else if constexpr (kIsRange<T>) {
      if (const std::string problem = RangeProblem(value, rule); !problem.empty())
        Fail(key, fmt::format("= [{}, {}]: {}", FormatNumber(value.lo), FormatNumber(value.hi),
                              problem));
    } else if constexpr (std::is_enum_v<T>) {
      if (EnumCode(value) < 0) Fail(key, "is not one of " + EnumNameList<T>());
    } else if constexpr (std::is_same_v<T, std::filesystem::path>) {
      if (rule.required || !value.empty())
        if (const std::string problem = RegularFileProblem(value); !problem.empty())
          Fail(key, "= " + value.string() + ": " + problem);
    } else if constexpr (std::is_same_v<T, Eigen::Isometry3d>) {
      if (const std::string problem = PoseProblem(value); !problem.empty()) Fail(key, problem);
    }
  }

  void Microseconds(const char* key, std::int64_t value_us, const FieldRule& rule = {}) {
    FieldRule seconds = rule.Seconds();
    (*this)(key, UsToSeconds(value_us), seconds);
  }

  template <class S>
  void Section(const char* key, const S& section, bool required = false);
  template <class S>
  void List(const char* key, const std::vector<S>& items, bool required = false);

  [[noreturn]] void Fail(std::string_view key, const std::string& what) const {
    throw vfg::Error(fmt::format("{}{}{} {}", path_, path_.empty() ? "" : ".", key, what));
  }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

class PathChecker final : public FieldChecker {
 public:
  explicit PathChecker(const Validator& v) : validator_(v) {}
  void Require(bool condition, std::string_view key, const std::string& reason) override {
    if (!condition) validator_.Fail(key, reason);
  }

 private:
  const Validator& validator_;
};

}  // namespace fields_detail

/// Reads the listed fields of `s` from `node`; absent optional keys keep their values.
template <class S>
void ReadListedFields(const ConfigNode& node, S& s) {
  fields_detail::Reader reader(node);
  S::Fields(s, reader);
}

/// Runs the struct's Check (if it has one), reporting at the lines of `node`.
template <class S>
void CheckFieldsAt(const ConfigNode& node, const S& s) {
  if constexpr (fields_detail::HasCheck<S>) {
    fields_detail::NodeChecker checker(node);
    s.Check(checker);
  }
}

/// ReadListedFields, the struct's Complete (if it has one), CheckFieldsAt, and any key not listed
/// refused (ConfigNode::Finish).
template <class S>
void ReadFields(const ConfigNode& node, S& s) {
  ReadListedFields(node, s);
  if constexpr (fields_detail::HasComplete<S>) s.Complete(node);
  CheckFieldsAt(node, s);
  node.Finish();
}

/// `base` with the keys `node` gives read over it (as ReadFields: checked, unknown keys refused),
/// e.g. a scenario changing some of its camera file's timing.
template <class S>
S ReadFieldsOver(const ConfigNode& node, S base) {
  ReadFields(node, base);
  return base;
}

/// Checks every field of `s` and its Check; throws vfg::Error "path.key = value: reason".
template <class S>
void ValidateFields(const S& s, const std::string& path) {
  fields_detail::Validator validator(path);
  S::Fields(s, validator);
  if constexpr (fields_detail::HasCheck<S>) {
    fields_detail::PathChecker checker(validator);
    s.Check(checker);
  }
}

// A std::optional section is engaged when its mapping is given.
template <class S>
void fields_detail::Reader::Section(const char* key, S& section, bool required) {
  const std::optional<ConfigNode> child =
      required ? std::optional<ConfigNode>(node_.Child(key)) : node_.MaybeChild(key);
  if (!child) return;
  if constexpr (kIsOptional<S>)
    ReadFields(*child, section.emplace());
  else
    ReadFields(*child, section);
}

template <class S>
void fields_detail::Reader::List(const char* key, std::vector<S>& items, bool required) {
  if (!required && !node_.Has(key)) return;
  items.clear();
  for (const ConfigNode& child : node_.Children(key)) ReadFields(child, items.emplace_back());
}

template <class S>
void fields_detail::Validator::Section(const char* key, const S& section, bool required) {
  const std::string path = path_.empty() ? std::string(key) : path_ + "." + key;
  if constexpr (kIsOptional<S>) {
    if (section)
      ValidateFields(*section, path);
    else if (required)
      Fail(key, "is required");
  } else {
    ValidateFields(section, path);
  }
}

template <class S>
void fields_detail::Validator::List(const char* key, const std::vector<S>& items, bool required) {
  if (required && items.empty()) Fail(key, "needs at least one entry");
  const std::string path = path_.empty() ? std::string(key) : path_ + "." + key;
  for (std::size_t i = 0; i < items.size(); ++i)
    ValidateFields(items[i], fmt::format("{}[{}]", path, i));
}

}  // namespace vfg
