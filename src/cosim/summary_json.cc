#include "cosim/summary_json.h"

#include <limits>

#include "core/field_json.h"

namespace vfg::cosim {
nlohmann::json SummaryToJson(const EpisodeSummary& s) { return RecordToJson(s); }

nlohmann::json ErrorSummaryJson(const std::string& detail) {
  EpisodeSummary s;
  s.status = RunStatus::kError;
  s.status_detail = detail;
  s.grasp_kept = false;
  return RecordToJson(s, RecordPart::kEssential);
}

EpisodeSummary ReadSummary(const nlohmann::json& j, const std::string& file) {
  EpisodeSummary s;
  RecordFromJson(j, file, s, RecordPart::kEssential);
  if (s.status != RunStatus::kError) {
    RecordFromJson(j, file, s);
  } else {
    // A run that failed has no final errors (empty cells in results.csv).
    const double unknown = std::numeric_limits<double>::quiet_NaN();
    s.final_position_error_m = s.final_attitude_error_deg = s.time_to_converge_s = unknown;
  }
  return s;
}

namespace {

// One camera as the scenario echo lists it: its camera file's fields with its entry's over them
// (the entry's name, role and frusta only for a camera of a rig).
nlohmann::json CameraToJson(const CameraSetup& setup, bool in_rig) {
  nlohmann::json j = FieldsToJson(setup.camera);
  nlohmann::json entry = FieldsToJson(setup);
  if (!in_rig)
    for (const char* key : {"name", "role", "frusta"}) entry.erase(key);
  j.update(entry);
  if (setup.no_tags)
    j["tags"] = "none";
  else if (setup.auto_tags)
    j["tags"] = {{"auto", FieldsToJson(*setup.auto_tags)}};
  else
    j["tags"] = setup.tags_file.string();
  return j;
}

}  // namespace

nlohmann::json ScenarioToJson(const Scenario& s) {
  nlohmann::json j = FieldsToJson(s);
  j["file"] = s.file.string();
  j["initial_state"] = FieldsToJson(s.initial);
  j["controller"] = FieldsToJson(s.controller);
  if (s.has_camera()) j["camera"] = CameraToJson(s.main_camera(), false);
  if (s.cameras.size() > 1) {
    j["cameras"] = nlohmann::json::array();
    for (const CameraSetup& c : s.cameras) j["cameras"].push_back(CameraToJson(c, true));
  }
  j["scene"] = FieldsToJson(s.look);
  j["scene"]["table"] = s.look.table;
  if (!s.look.backdrop) j["scene"].erase("backdrop");
  j["occluders"] = nlohmann::json::array();
  for (const OccluderSpec& o : s.occluders) j["occluders"].push_back(FieldsToJson(o));
  return j;
}

}  // namespace vfg::cosim
