#pragma once
// One list of fields per output record (summary.json, a results.csv row, scene_episode.json).
// A record names each field once, with its member and how it is written,
//
//   template <class Self, class V>
//   void FieldsOf(Self& s, V& v) {             // or a static Fields(Self&, V&) in the struct
//     v.Version("schema_version", kVersion, Essential());  // a reader refuses another version
//     v("status", s.status, Essential());      // also in the short record (an error summary)
//     v("wall_time_s", s.wall_time_s, CsvNumber("{:.4f}"));
//     v.Section("stage_wall_time_s", s.stage_times);
//     v.List("cameras", s.cameras, WrittenFrom(2));  // left out with fewer entries
//     v.Derived("trace_mode_codes", Legend());       // written, never read (not a member)
//     v.Columns(s.parameters);                       // CSV only: columns the writer names
//   }
//
// and every use walks that list: RecordToJson (keys sorted, as nlohmann::json keeps them),
// RecordFromJson (strict: a missing key, a wrong type or another version is an error naming
// the file and the key), RecordCsvHeader and RecordCsvRow (the header and a row of a CSV file,
// from the same list, so they cannot drift apart).
//
// Field types: double (not finite: null in JSON, an empty CSV cell), float, bool, integers,
// std::string, std::optional<double>, enums with a name table (by name), std::map<enum, count>
// (an object keyed by the enum's names), std::vector<double>, std::vector<std::string>,
// std::vector<std::pair<double, double>> (a list of [a, b]), and nested records with lists of their
// own (Section, List). A CSV row takes the scalar ones (bool as 1/0, enums by name, numbers by
// their CsvNumber format).

#include <fmt/format.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "core/enum_names.h"
#include "core/error.h"

namespace vfg {

/// How one field of an output record is written (the third argument of a list's line).
struct RecordFormat {
  const char* csv_number = "{:.9g}";  ///< a number's CSV cell (fmt format)
  bool essential = false;             ///< also in the short record (RecordPart::kEssential)
  std::size_t written_from = 0;       ///< a list left out with fewer entries than this
};
inline RecordFormat Essential() { return {.essential = true}; }
inline RecordFormat CsvNumber(const char* format) { return {.csv_number = format}; }
inline RecordFormat WrittenFrom(std::size_t entries) { return {.written_from = entries}; }

/// The whole record, or only its essential fields (e.g. the summary of a run that failed).
enum class RecordPart { kAll, kEssential };

/// A legend of a numeric column (code -> name) as a JSON object {"0": name, ...} (a Derived
/// field's value).
nlohmann::json LegendJson(const std::map<int, std::string>& legend);

namespace record_detail {

template <class S, class V>
concept HasStaticFields = requires(S& s, V& v) {
  std::remove_const_t<S>::Fields(s, v);
};

// A record's list: its static Fields, or a FieldsOf(s, v) beside it (found by argument-
// dependent lookup) for a struct whose header keeps no list.
template <class S, class V>
void VisitFields(S& s, V& v) {
  if constexpr (HasStaticFields<S, V>)
    std::remove_const_t<S>::Fields(s, v);
  else
    FieldsOf(s, v);
}

template <class T>
constexpr bool kIsEnumMap = false;
template <class E, class N>
constexpr bool kIsEnumMap<std::map<E, N>> = std::is_enum_v<E>;
template <class T>
constexpr bool kIsOptional = false;
template <class T>
constexpr bool kIsOptional<std::optional<T>> = true;

template <class T>
nlohmann::json ToJson(const T& v, const RecordFormat& f) {
  if constexpr (std::is_floating_point_v<T>) {
    return std::isfinite(v) ? nlohmann::json(static_cast<double>(v)) : nlohmann::json();
  } else if constexpr (kIsOptional<T>) {
    return v ? ToJson(*v, f) : nlohmann::json();
  } else if constexpr (std::is_enum_v<T>) {
    return EnumName(v);
  } else if constexpr (kIsEnumMap<T>) {
    nlohmann::json j = nlohmann::json::object();
    for (const auto& [key, count] : v) j[EnumName(key)] = count;
    return j;
  } else if constexpr (std::is_same_v<T, std::vector<double>>) {
    nlohmann::json j = nlohmann::json::array();
    for (double x : v) j.push_back(ToJson(x, f));
    return j;
  } else {
    return v;
  }
}

class JsonWriter {
 public:
  explicit JsonWriter(RecordPart part) : part_(part) {}

  template <class T>
  void operator()(const char* key, const T& value, const RecordFormat& f = {}) {
    if (Wanted(f)) json_[key] = ToJson(value, f);
  }
  void Version(const char* key, int version, const RecordFormat& f = {}) {
    if (Wanted(f)) json_[key] = version;
  }
  void Columns(const std::vector<std::pair<std::string, std::string>>&) {}  // CSV only
  void Derived(const char* key, const nlohmann::json& value, const RecordFormat& f = {}) {
    if (Wanted(f)) json_[key] = value;
  }
  template <class S>
  void Section(const char* key, const S& section, const RecordFormat& f = {});
  template <class S>
  void List(const char* key, const std::vector<S>& items, const RecordFormat& f = {});

  nlohmann::json& json() { return json_; }

 private:
  bool Wanted(const RecordFormat& f) const { return part_ == RecordPart::kAll || f.essential; }
  RecordPart part_;
  nlohmann::json json_ = nlohmann::json::object();
};

// Reads the listed fields of a record from a JSON object; errors name the file and the key path.
class JsonReader {
 public:
  JsonReader(const nlohmann::json& j, std::string file, std::string path, RecordPart part)
      : j_(j), file_(std::move(file)), path_(std::move(path)), part_(part) {}

  template <class T>
  void operator()(const char* key, T& value, const RecordFormat& f = {}) {
    if (Wanted(f)) Read(key, At(key), value, f);
  }
  void Version(const char* key, int version, const RecordFormat& f = {}) const;
  void Derived(const char*, const nlohmann::json&, const RecordFormat& = {}) {}
  void Columns(const std::vector<std::pair<std::string, std::string>>&) {}  // CSV only
  template <class S>
  void Section(const char* key, S& section, const RecordFormat& f = {});
  template <class S>
  void List(const char* key, std::vector<S>& items, const RecordFormat& f = {});

 private:
  bool Wanted(const RecordFormat& f) const { return part_ == RecordPart::kAll || f.essential; }
  const nlohmann::json& At(const char* key) const;
  std::string Path(const char* key) const { return path_.empty() ? key : path_ + "." + key; }
  [[noreturn]] void Fail(const char* key, const char* type, const nlohmann::json& got) const;
  double Number(const char* key, const nlohmann::json& j) const;
  std::int64_t WholeNumber(const char* key, const nlohmann::json& j) const;
  template <class E>
  E Enum(const char* key, const nlohmann::json& j) const;
  template <class T>
  void Read(const char* key, const nlohmann::json& j, T& value, const RecordFormat& f) const;

  const nlohmann::json& j_;
  std::string file_, path_;
  RecordPart part_;
};

/// A CSV field, quoted when it holds a comma, quote or newline.
std::string CsvField(const std::string& s);

// A number's cell: `format` (fmt), or empty when it is not finite.
std::string CsvNumberCell(double v, const char* format);

// The header (names) or a row (values) of a CSV file, one cell per listed field.
class CsvWriter {
 public:
  /// `columns`: the names of the record's Columns (e.g. a sweep's parameters), in order.
  CsvWriter(bool header, const std::vector<std::string>& columns)
      : header_(header), columns_(columns) {}

  template <class T>
  void operator()(const char* key, const T& value, const RecordFormat& f = {}) {
    cells_.push_back(header_ ? CsvField(key) : Cell(value, f));
  }
  /// One cell per named column: the value given for that name (empty if none).
  void Columns(const std::vector<std::pair<std::string, std::string>>& values);

  std::string Line() const;

 private:
  template <class T>
  static std::string Cell(const T& value, const RecordFormat& f) {
    if constexpr (std::is_same_v<T, bool>)
      return value ? "1" : "0";
    else if constexpr (std::is_floating_point_v<T>)
      return CsvNumberCell(static_cast<double>(value), f.csv_number);
    else if constexpr (kIsOptional<T>)
      return value ? Cell(*value, f) : std::string();
    else if constexpr (std::is_enum_v<T>)
      return EnumName(value);
    else if constexpr (std::is_integral_v<T>)
      return std::to_string(value);
    else
      return CsvField(value);
  }

  bool header_;
  const std::vector<std::string>& columns_;
  std::vector<std::string> cells_;
};

}  // namespace record_detail

/// The record as a JSON object (all of it, or its essential fields).
template <class S>
nlohmann::json RecordToJson(const S& s, RecordPart part = RecordPart::kAll) {
  record_detail::JsonWriter writer(part);
  record_detail::VisitFields(s, writer);
  return writer.json();
}

/// Reads the record's listed fields (all of them, or its essential ones) from `j`; `file` names
/// it in errors. Throws vfg::Error "FILE: key 'k' is missing", "... must be a number, got ...",
/// "FILE: schema_version 0 (this vfgrasp reads 1) ..." or, for a file without one, "FILE: no
/// schema_version (this vfgrasp reads 1): written by an older vfgrasp ...".
template <class S>
void RecordFromJson(const nlohmann::json& j, const std::string& file, S& s,
                    RecordPart part = RecordPart::kAll) {
  if (!j.is_object()) throw vfg::Error(fmt::format("{}: not a JSON object", file));
  record_detail::JsonReader reader(j, file, "", part);
  record_detail::VisitFields(s, reader);
}

/// The CSV header line of records of type S (`columns`: the names of its Columns).
template <class S>
std::string RecordCsvHeader(const std::vector<std::string>& columns = {}) {
  record_detail::CsvWriter writer(true, columns);
  const S s{};
  record_detail::VisitFields(s, writer);
  return writer.Line();
}

/// The CSV line of one record, cell by cell as RecordCsvHeader names them.
template <class S>
std::string RecordCsvRow(const S& s, const std::vector<std::string>& columns = {}) {
  record_detail::CsvWriter writer(false, columns);
  record_detail::VisitFields(s, writer);
  return writer.Line();
}

// ---- the templates declared above ----

template <class S>
void record_detail::JsonWriter::Section(const char* key, const S& section, const RecordFormat& f) {
  if (Wanted(f)) json_[key] = RecordToJson(section, part_);
}

template <class S>
void record_detail::JsonWriter::List(const char* key, const std::vector<S>& items,
                                     const RecordFormat& f) {
  if (!Wanted(f) || items.size() < f.written_from) return;
  nlohmann::json list = nlohmann::json::array();
  for (const S& item : items) list.push_back(RecordToJson(item, part_));
  json_[key] = list;
}

template <class S>
void record_detail::JsonReader::Section(const char* key, S& section, const RecordFormat& f) {
  if (!Wanted(f)) return;
  const nlohmann::json& j = At(key);
  if (!j.is_object()) Fail(key, "an object", j);
  JsonReader reader(j, file_, Path(key), part_);
  VisitFields(section, reader);
}

template <class S>
void record_detail::JsonReader::List(const char* key, std::vector<S>& items,
                                     const RecordFormat& f) {
  items.clear();
  if (!Wanted(f) || (f.written_from > 0 && !j_.contains(key))) return;
  const nlohmann::json& j = At(key);
  if (!j.is_array()) Fail(key, "a list", j);
  for (std::size_t i = 0; i < j.size(); ++i) {
    if (!j[i].is_object()) Fail(key, "a list of objects", j);
    JsonReader reader(j[i], file_, fmt::format("{}[{}]", Path(key), i), part_);
    VisitFields(items.emplace_back(), reader);
  }
}

template <class E>
E record_detail::JsonReader::Enum(const char* key, const nlohmann::json& j) const {
  if (!j.is_string()) Fail(key, "a string", j);
  const std::optional<E> parsed = ParseEnum<E>(j.get<std::string>());
  if (!parsed)
    throw vfg::Error(fmt::format("{}: key '{}' must be one of {}, got '{}'", file_, Path(key),
                                 EnumNameList<E>(), j.get<std::string>()));
  return *parsed;
}

template <class T>
void record_detail::JsonReader::Read(const char* key, const nlohmann::json& j, T& value,
                                     const RecordFormat& f) const {
  if constexpr (std::is_same_v<T, bool>) {
    if (!j.is_boolean()) Fail(key, "true or false", j);
    value = j.get<bool>();
  } else if constexpr (std::is_floating_point_v<T>) {
    value = j.is_null() ? std::numeric_limits<T>::quiet_NaN() : static_cast<T>(Number(key, j));
  } else if constexpr (kIsOptional<T>) {
    value.reset();
    if (!j.is_null()) Read(key, j, value.emplace(), f);
  } else if constexpr (std::is_integral_v<T>) {
    value = static_cast<T>(WholeNumber(key, j));
  } else if constexpr (std::is_enum_v<T>) {
    value = Enum<T>(key, j);
  } else if constexpr (std::is_same_v<T, std::string>) {
    if (!j.is_string()) Fail(key, "a string", j);
    value = j.get<std::string>();
  } else if constexpr (kIsEnumMap<T>) {
    if (!j.is_object()) Fail(key, "an object of counts by name", j);
    value.clear();
    for (const auto& item : j.items())
      value[Enum<typename T::key_type>(key, nlohmann::json(item.key()))] =
          static_cast<typename T::mapped_type>(WholeNumber(key, item.value()));
  } else if constexpr (std::is_same_v<T, std::vector<std::pair<double, double>>>) {
    if (!j.is_array()) Fail(key, "a list", j);
    value.clear();
    for (const nlohmann::json& pair : j) {
      if (!pair.is_array() || pair.size() != 2 || !pair[0].is_number() || !pair[1].is_number())
        Fail(key, "a list of [a, b] pairs", j);
      value.emplace_back(pair[0].get<double>(), pair[1].get<double>());
    }
  } else {
    static_assert(std::is_same_v<T, std::vector<double>> ||
                  std::is_same_v<T, std::vector<std::string>>);
    if (!j.is_array()) Fail(key, "a list", j);
    value.clear();
    for (const nlohmann::json& entry : j) Read(key, entry, value.emplace_back(), f);
  }
}

}  // namespace vfg
