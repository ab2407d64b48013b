#include "cosim/summary_json.h"

#include <fmt/format.h>

#include <cmath>

#include "core/error.h"
#include "core/field_json.h"

namespace vfg::cosim {

nlohmann::json NumberOrNull(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
}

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

nlohmann::json Numbers(const std::vector<double>& v) {
  nlohmann::json a = nlohmann::json::array();
  for (double x : v) a.push_back(NumberOrNull(x));
  return a;
}

nlohmann::json Legend(const std::map<int, std::string>& legend) {
  nlohmann::json j;
  for (const auto& [code, name] : legend) j[std::to_string(code)] = name;
  return j;
}

// Each camera of a rig over the run (rigs of two or more cameras).
nlohmann::json CameraStatsJson(const std::vector<CameraStats>& cameras) {
  nlohmann::json out = nlohmann::json::array();
  for (const CameraStats& c : cameras) {
    nlohmann::json reasons = nlohmann::json::object();
    for (const auto& [reason, count] : c.unavailable_reasons) reasons[EnumName(reason)] = count;
    out.push_back({{"name", c.name},
                   {"role", EnumName(c.role)},
                   {"frames", c.frames},
                   {"valid_frames", c.valid_frames},
                   {"unavailable_reasons", reasons},
                   {"fused_contributions", c.fused_contributions}});
  }
  return out;
}

}  // namespace

nlohmann::json SummaryToJson(const EpisodeSummary& s) {
  nlohmann::json j;
  j["schema_version"] = kSummarySchemaVersion;
  j["status"] = EnumName(s.status);
  j["status_detail"] = s.status_detail;
  j["grasp_kept"] = s.grasp_kept;
  j["final_position_error_m"] = NumberOrNull(s.final_position_error_m);
  j["final_attitude_error_deg"] = NumberOrNull(s.final_attitude_error_deg);
  j["time_to_converge_s"] = NumberOrNull(s.time_to_converge_s);
  j["min_dr_m"] = NumberOrNull(s.min_dr_m);
  j["max_dr_m"] = NumberOrNull(s.max_dr_m);
  j["sim_time_s"] = s.sim_time_s;
  j["wall_time_s"] = s.wall_time_s;
  j["real_time_factor"] = s.real_time_factor;
  j["physics_steps"] = s.physics_steps;
  j["control_steps"] = s.control_steps;
  j["slip_steps"] = s.slip_steps;
  j["max_tangential_over_normal"] = s.max_tangential_over_normal;
  j["controller"] = s.controller;
  nlohmann::json intervals = nlohmann::json::array();
  for (const auto& [t0, t1] : s.outage.unavailable_intervals) intervals.push_back({t0, t1});
  j["unavailable_intervals"] = intervals;
  j["longest_outage_s"] = s.outage.longest_outage_s;
  j["switch_count"] = s.switch_count;
  j["max_switch_torque_jump_ratio"] = NumberOrNull(s.outage.max_loss_torque_jump_ratio);
  j["max_recovery_torque_jump_ratio"] = NumberOrNull(s.outage.max_recovery_torque_jump_ratio);
  j["position_error_at_loss_m"] = NumberOrNull(s.outage.position_error_at_loss_m);
  j["position_error_at_recovery_m"] = NumberOrNull(s.outage.position_error_at_recovery_m);
  j["max_position_error_during_outage_m"] =
      NumberOrNull(s.outage.max_position_error_during_outage_m);
  j["camera_frames"] = s.camera_frames;
  j["valid_frames"] = s.valid_frames;
  nlohmann::json reasons = nlohmann::json::object();
  for (const auto& [reason, count] : s.unavailable_reasons) reasons[EnumName(reason)] = count;
  j["unavailable_reasons"] = reasons;
  nlohmann::json extents = nlohmann::json::object();
  for (const auto& [extent, count] : s.capture_extents) extents[EnumName(extent)] = count;
  j["capture_extents"] = extents;
  j["region_pixels"] = s.region_pixels;
  if (s.cameras.size() > 1) j["cameras"] = CameraStatsJson(s.cameras);
  j["trace_unavailable_reason_codes"] = Legend(AvailabilityCodeLegend());
  j["trace_mode_codes"] = Legend(EnumCodeLegend<control::ControlMode>());
  const StageTimes& st = s.stage_times;
  j["stage_wall_time_s"] = {{"physics", st.physics}, {"control", st.control},
                            {"scene", st.scene},     {"render", st.render},
                            {"detect", st.detect},   {"pose", st.pose},
                            {"video", st.video},     {"camera_wait", st.camera_wait}};
  j["overlapped_frames"] = s.overlapped_frames;
  const EquilibriumCheck& e = s.equilibrium;
  j["equilibrium"] = {{"normal_force_N", Numbers(e.normal_force_N)},
                      {"k_dr2_N", Numbers(e.k_dr2_N)},
                      {"pure_normal_balance_N", Numbers(e.balance_force_N)},
                      {"tangential_over_normal", Numbers(e.tangential_over_normal)},
                      {"max_law_error", NumberOrNull(e.max_law_error)},
                      {"max_balance_error", NumberOrNull(e.max_balance_error)}};
  return j;
}

nlohmann::json ErrorSummaryJson(const std::string& detail) {
  return {{"schema_version", kSummarySchemaVersion},
          {"status", EnumName(RunStatus::kError)},
          {"status_detail", detail},
          {"grasp_kept", false}};
}

namespace {

// The value of a required key, of JSON type `type` ("number or null" accepts null).
const nlohmann::json& Required(const nlohmann::json& j, const char* key, const std::string& file,
                               bool (nlohmann::json::*is_type)() const, const char* type) {
  if (!j.contains(key))
    throw vfg::Error(
        fmt::format("{}: key '{}' is missing (written by another vfgrasp version?)", file, key));
  if (!(j[key].*is_type)())
    throw vfg::Error(
        fmt::format("{}: key '{}' must be {}, got {}", file, key, type, j[key].dump()));
  return j[key];
}

double RequiredNumber(const nlohmann::json& j, const char* key, const std::string& file) {
  return Required(j, key, file, &nlohmann::json::is_number, "a number").get<double>();
}

std::optional<double> NumberOrNullAt(const nlohmann::json& j, const char* key,
                                     const std::string& file) {
  if (j.contains(key) && j[key].is_null()) return std::nullopt;
  return RequiredNumber(j, key, file);
}

}  // namespace

SummaryRecord ReadSummary(const nlohmann::json& j, const std::string& file) {
  if (!j.is_object()) throw vfg::Error(fmt::format("{}: not a JSON object", file));
  const int version = static_cast<int>(RequiredNumber(j, "schema_version", file));
  if (version != kSummarySchemaVersion)
    throw vfg::Error(fmt::format("{}: schema_version {} (this vfgrasp reads {})", file, version,
                                 kSummarySchemaVersion));
  SummaryRecord r;
  const std::string status =
      Required(j, "status", file, &nlohmann::json::is_string, "a string").get<std::string>();
  const std::optional<RunStatus> parsed = ParseEnum<RunStatus>(status);
  if (!parsed)
    throw vfg::Error(fmt::format("{}: key 'status' must be one of {}, got '{}'", file,
                                 EnumNameList<RunStatus>(), status));
  r.status = *parsed;
  r.status_detail = Required(j, "status_detail", file, &nlohmann::json::is_string, "a string");
  if (r.status == RunStatus::kError) return r;
  r.grasp_kept = Required(j, "grasp_kept", file, &nlohmann::json::is_boolean, "true or false");
  r.final_position_error_m = NumberOrNullAt(j, "final_position_error_m", file);
  r.final_attitude_error_deg = NumberOrNullAt(j, "final_attitude_error_deg", file);
  r.time_to_converge_s = NumberOrNullAt(j, "time_to_converge_s", file);
  r.position_error_at_recovery_m = NumberOrNullAt(j, "position_error_at_recovery_m", file);
  r.max_position_error_during_outage_m =
      NumberOrNullAt(j, "max_position_error_during_outage_m", file);
  r.switch_count = static_cast<int>(RequiredNumber(j, "switch_count", file));
  r.sim_time_s = RequiredNumber(j, "sim_time_s", file);
  r.wall_time_s = RequiredNumber(j, "wall_time_s", file);
  for (const nlohmann::json& iv :
       Required(j, "unavailable_intervals", file, &nlohmann::json::is_array, "a list")) {
    if (!iv.is_array() || iv.size() != 2 || !iv[0].is_number() || !iv[1].is_number())
      throw vfg::Error(fmt::format(
          "{}: key 'unavailable_intervals' must hold [t0, t1] pairs, got {}", file, iv.dump()));
    r.unavailable_intervals.emplace_back(iv[0].get<double>(), iv[1].get<double>());
  }
  return r;
}

namespace {

// One camera as summary.json's scenario echo lists it.
nlohmann::json CameraToJson(const CameraSetup& setup) {
  const cam::CameraConfig& c = setup.camera;
  nlohmann::json j = FieldsToJson(c);
  j["model"] = setup.model_file.string();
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
