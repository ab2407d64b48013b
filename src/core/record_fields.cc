#include "core/record_fields.h"

namespace vfg {

nlohmann::json LegendJson(const std::map<int, std::string>& legend) {
  nlohmann::json j;
  for (const auto& [code, name] : legend) j[std::to_string(code)] = name;
  return j;
}

}  // namespace vfg

namespace vfg::record_detail {

void JsonReader::Version(const char* key, int version, const RecordFormat& f) const {
  if (!Wanted(f)) return;
  if (!j_.contains(key))  // the files written before their layout had a version
    throw vfg::Error(fmt::format(
        "{}: no {} (this vfgrasp reads {}): written by an older vfgrasp; run it again with "
        "this one",
        file_, Path(key), version));
  const std::int64_t found = WholeNumber(key, At(key));
  if (found == version) return;
  throw vfg::Error(fmt::format(
      "{}: {} {} (this vfgrasp reads {}): written by {} vfgrasp; {}", file_, Path(key), found,
      version, found < version ? "an older" : "a newer",
      found < version ? "run it again with this one" : "read it with the vfgrasp that wrote it"));
}

const nlohmann::json& JsonReader::At(const char* key) const {
  if (!j_.contains(key))
    throw vfg::Error(fmt::format("{}: key '{}' is missing (written by another vfgrasp version?)",
                                 file_, Path(key)));
  return j_[key];
}

void JsonReader::Fail(const char* key, const char* type, const nlohmann::json& got) const {
  throw vfg::Error(
      fmt::format("{}: key '{}' must be {}, got {}", file_, Path(key), type, got.dump()));
}

double JsonReader::Number(const char* key, const nlohmann::json& j) const {
  if (!j.is_number()) Fail(key, "a number", j);
  return j.get<double>();
}

std::int64_t JsonReader::WholeNumber(const char* key, const nlohmann::json& j) const {
  if (!j.is_number()) Fail(key, "a number", j);
  if (!j.is_number_integer()) Fail(key, "a whole number", j);
  return j.get<std::int64_t>();
}

std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string CsvNumberCell(double v, const char* format) {
  return std::isfinite(v) ? fmt::format(fmt::runtime(format), v) : std::string();
}

void CsvWriter::Columns(const std::vector<std::pair<std::string, std::string>>& values) {
  for (const std::string& column : columns_) {
    std::string value;
    for (const auto& [name, v] : values)
      if (name == column) value = v;
    cells_.push_back(CsvField(header_ ? column : value));
  }
}

std::string CsvWriter::Line() const {
  std::string line;
  for (const std::string& cell : cells_) line += (line.empty() ? "" : ",") + cell;
  return line + "\n";
}

}  // namespace vfg::record_detail
