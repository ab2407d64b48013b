#include "cosim/summary_json.h"

#include <limits>

#include "core/field_json.h"

namespace vfg::cosim {
namespace {

nlohmann::json Vec(const Eigen::VectorXd& v) {
  nlohmann::json a = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

nlohmann::json Mat(const Eigen::Matrix3d& m) {
  nlohmann::json a = nlohmann::json::array();
  for (int r = 0; r < 3; ++r) a.push_back({m(r, 0), m(r, 1), m(r, 2)});
  return a;
}

}  // namespace

nlohmann::json LegendJson(const std::map<int, std::string>& legend) {
  nlohmann::json j;
  for (const auto& [code, name] : legend) j[std::to_string(code)] = name;
  return j;
}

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

// One camera as summary.json's scenario echo lists it.
nlohmann::json CameraToJson(const CameraSetup& setup) {
  const cam::CameraConfig& c = setup.camera;
  nlohmann::json j = FieldsToJson(c);
  j["model"] = setup.model_file.string();
  if (setup.auto_tags)
    j["tags"] = {{"auto", FieldsToJson(*setup.auto_tags)}};
  else
    j["tags"] = setup.tags_file.string();
  j["clip"] = {c.near_m, c.far_m};
  j["mount"] = {{"link", c.mount.link},
                {"position", Vec(c.mount.pose.translation())},
                {"rotation", Mat(c.mount.pose.linear())}};
  nlohmann::json path = nlohmann::json::array();
  for (const Keyframe& k : setup.look_at_path.keys())
    path.push_back({{"t", k.t_s}, {"look_at", Vec(k.value)}});
  j["look_at_path"] = path;
  return j;
}

}  // namespace

nlohmann::json ScenarioToJson(const Scenario& s) {
  nlohmann::json j = FieldsToJson(s);
  j["file"] = s.file.string();
  j["initial_state"] = FieldsToJson(s.initial);
  j["initial_state"]["q"] = Vec(s.initial.q);
  const control::ControllerConfig& k = s.controller;
  j["controller"] = FieldsToJson(k);
  j["controller"]["damping"] = Vec(k.damping);
  j["controller"]["R_d_given"] = Mat(k.R_d_given);
  j["controller"]["R_d"] = Mat(k.R_d);
  j["controller"]["R_d_projection_residual"] = k.R_d_projection_residual;
  if (s.has_camera()) j["camera"] = CameraToJson(s.main_camera());
  if (s.cameras.size() > 1) {
    j["cameras"] = nlohmann::json::array();
    for (const CameraSetup& c : s.cameras) {
      nlohmann::json cj = CameraToJson(c);
      cj["name"] = c.name;
      cj["role"] = EnumName(c.role);
      cj["frusta"] = c.frusta;
      j["cameras"].push_back(cj);
    }
  }
  j["scene"] = FieldsToJson(s.look);
  j["scene"]["table"] = s.look.table;
  if (const std::optional<Backdrop>& b = s.look.backdrop) {
    j["scene"]["backdrop"] = FieldsToJson(*b);
    j["scene"]["backdrop"]["tiles"] = {b->tiles_u, b->tiles_v};
  }
  nlohmann::json occluders = nlohmann::json::array();
  for (const OccluderSpec& o : s.occluders) {
    nlohmann::json path = nlohmann::json::array();
    for (const Keyframe& k : o.path.keys())
      path.push_back({{"t", k.t_s}, {"position", Vec(k.value)}});
    occluders.push_back({{"name", o.name},
                         {"size", Vec(2 * o.half_extents_m)},
                         {"color", Vec(o.rgb.cast<double>())},
                         {"path", path}});
  }
  j["occluders"] = occluders;
  return j;
}

}  // namespace vfg::cosim
