#pragma once
// JSON forms of a run's summary and of its resolved scenario (for summary.json, manifest.json).

#include <concepts>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/record_fields.h"
#include "cosim/episode.h"
#include "cosim/scenario.h"

namespace vfg::cosim {

/// Version of summary.json's layout (its `schema_version`); raised when a key changes meaning
/// or goes away.
inline constexpr int kSummarySchemaVersion = 1;

/// A legend of a numeric trace column (code -> name) as a JSON object {"0": name, ...}.
nlohmann::json LegendJson(const std::map<int, std::string>& legend);

// summary.json's fields, one line each: key, member, how it is written (core/record_fields.h).
// An error summary (RecordPart::kEssential) has the Essential() ones.
template <class Self, class V>
void FieldsOf(Self& s, V& v) requires std::same_as<std::remove_const_t<Self>, EpisodeSummary> {
  v.Version("schema_version", kSummarySchemaVersion);
  v("status", s.status, Essential());
  v("status_detail", s.status_detail, Essential());
  v("grasp_kept", s.grasp_kept, Essential());
  v("final_position_error_m", s.final_position_error_m);
  v("final_attitude_error_deg", s.final_attitude_error_deg);
  v("time_to_converge_s", s.time_to_converge_s);
  v("min_dr_m", s.min_dr_m);
  v("max_dr_m", s.max_dr_m);
  v("sim_time_s", s.sim_time_s);
  v("wall_time_s", s.wall_time_s);
  v("real_time_factor", s.real_time_factor);
  v("physics_steps", s.physics_steps);
  v("control_steps", s.control_steps);
  v("slip_steps", s.slip_steps);
  v("max_tangential_over_normal", s.max_tangential_over_normal);
  v("controller", s.controller);
  v("unavailable_intervals", s.outage.unavailable_intervals);
  v("longest_outage_s", s.outage.longest_outage_s);
  v("switch_count", s.switch_count);
  v("max_switch_torque_jump_ratio", s.outage.max_loss_torque_jump_ratio);
  v("max_recovery_torque_jump_ratio", s.outage.max_recovery_torque_jump_ratio);
  v("position_error_at_loss_m", s.outage.position_error_at_loss_m);
  v("position_error_at_recovery_m", s.outage.position_error_at_recovery_m);
  v("max_position_error_during_outage_m", s.outage.max_position_error_during_outage_m);
  v("camera_frames", s.camera_frames);
  v("valid_frames", s.valid_frames);
  v("unavailable_reasons", s.unavailable_reasons);
  v("capture_extents", s.capture_extents);
  v("region_pixels", s.region_pixels);
  v.List("cameras", s.cameras, WrittenFrom(2));
  v.Derived("trace_unavailable_reason_codes", LegendJson(AvailabilityCodeLegend()));
  v.Derived("trace_mode_codes", LegendJson(EnumCodeLegend<control::ControlMode>()));
  v.Section("stage_wall_time_s", s.stage_times);
  v("overlapped_frames", s.overlapped_frames);
  v.Section("equilibrium", s.equilibrium);
}

template <class Self, class V>
void FieldsOf(Self& s, V& v) requires std::same_as<std::remove_const_t<Self>, CameraStats> {
  v("name", s.name);
  v("role", s.role);
  v("frames", s.frames);
  v("valid_frames", s.valid_frames);
  v("unavailable_reasons", s.unavailable_reasons);
  v("fused_contributions", s.fused_contributions);
}

template <class Self, class V>
void FieldsOf(Self& s, V& v) requires std::same_as<std::remove_const_t<Self>, StageTimes> {
  v("physics", s.physics);
  v("control", s.control);
  v("scene", s.scene);
  v("render", s.render);
  v("detect", s.detect);
  v("pose", s.pose);
  v("video", s.video);
  v("camera_wait", s.camera_wait);
}

template <class Self, class V>
void FieldsOf(Self& s, V& v) requires std::same_as<std::remove_const_t<Self>, EquilibriumCheck> {
  v("normal_force_N", s.normal_force_N);
  v("k_dr2_N", s.k_dr2_N);
  v("pure_normal_balance_N", s.balance_force_N);
  v("tangential_over_normal", s.tangential_over_normal);
  v("max_law_error", s.max_law_error);
  v("max_balance_error", s.max_balance_error);
}

/// summary.json: status, grasp_kept, errors, dr range, timing, equilibrium check.
nlohmann::json SummaryToJson(const EpisodeSummary& s);

/// summary.json of a run that could not produce one (a sweep's failed child): status "error"
/// and the essential fields.
nlohmann::json ErrorSummaryJson(const std::string& detail);

/// Reads a parsed summary.json (`file` names it in errors) from the same list. An error summary
/// needs only the essential fields; any other needs every key. A missing key, a wrong type, an
/// unknown name or another schema_version throws vfg::Error naming the file and the key (and
/// both versions). Not-finite numbers (null) read back as NaN.
EpisodeSummary ReadSummary(const nlohmann::json& j, const std::string& file);

/// The scenario with every default filled in, as it was run.
nlohmann::json ScenarioToJson(const Scenario& s);

}  // namespace vfg::cosim
