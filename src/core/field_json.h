#pragma once
// The JSON echo of a struct's field list (core/field_list.h): each field under its YAML key,
// enums by name, files as paths, vectors as lists, matrices as lists of rows.

#include <cmath>
#include <nlohmann/json.hpp>

#include "core/field_list.h"

namespace vfg {

template <class S>
nlohmann::json FieldsToJson(const S& s);

namespace fields_detail {

template <class T>
nlohmann::json ToJson(const T& v) {
  if constexpr (kIsOptional<T>) {
    return v ? ToJson(*v) : nlohmann::json();
  } else if constexpr (std::is_enum_v<T>) {
    return EnumName(v);
  } else if constexpr (std::is_same_v<T, std::filesystem::path>) {
    return v.string();
  } else if constexpr (std::is_same_v<T, Eigen::Vector3d> || std::is_same_v<T, Eigen::Vector3f>) {
    return {static_cast<double>(v.x()), static_cast<double>(v.y()), static_cast<double>(v.z())};
  } else if constexpr (std::is_same_v<T, Eigen::Vector2d> || std::is_same_v<T, Eigen::Vector2i>) {
    return {v.x(), v.y()};
  } else if constexpr (std::is_same_v<T, Interval> || std::is_same_v<T, IntRange>) {
    return {v.lo, v.hi};
  } else if constexpr (std::is_same_v<T, Eigen::Matrix3d>) {
    nlohmann::json rows = nlohmann::json::array();
    for (int r = 0; r < 3; ++r) rows.push_back({v(r, 0), v(r, 1), v(r, 2)});
    return rows;
  } else if constexpr (std::is_floating_point_v<T>) {
    return std::isfinite(v) ? nlohmann::json(static_cast<double>(v)) : nlohmann::json();
  } else {
    return v;
  }
}

class JsonWriter {
 public:
  template <class T>
  void operator()(const char* key, const T& value, const FieldRule& = {}) {
    if constexpr (std::is_same_v<T, Eigen::Isometry3d>) {
      // A pose is echoed resolved (a look_at as its rotation), beside its siblings.
      json_["position"] = ToJson(Eigen::Vector3d(value.translation()));
      json_["rotation"] = ToJson(Eigen::Matrix3d(value.linear()));
    } else {
      json_[key] = ToJson(value);
    }
  }
  void Microseconds(const char* key, std::int64_t value_us, const FieldRule& = {}) {
    json_[key] = UsToSeconds(value_us);
  }
  template <class S>
  void Section(const char* key, const S& section, bool = false) {
    if constexpr (kIsOptional<S>)
      json_[key] = section ? FieldsToJson(*section) : nlohmann::json();
    else
      json_[key] = FieldsToJson(section);
  }
  template <class S>
  void List(const char* key, const std::vector<S>& items, bool = false) {
    nlohmann::json list = nlohmann::json::array();
    for (const S& item : items) list.push_back(FieldsToJson(item));
    json_[key] = list;
  }
  nlohmann::json& json() { return json_; }

 private:
  nlohmann::json json_ = nlohmann::json::object();
};

}  // namespace fields_detail

template <class S>
nlohmann::json FieldsToJson(const S& s) {
  fields_detail::JsonWriter writer;
  S::Fields(s, writer);
  return writer.json();
}

}  // namespace vfg
