// summary.json written and read back: a schema version, every key the readers need, and clear
// errors (never defaults) for a missing key, a wrong type, an unknown status or another version.

#include "cosim/summary_json.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/error.h"

namespace vfg::cosim {
namespace {

EpisodeSummary Example() {
  EpisodeSummary s;
  s.status = RunStatus::kDropped;
  s.status_detail = "fingertip 2 out of contact";
  s.final_position_error_m = 0.012;
  s.final_attitude_error_deg = std::numeric_limits<double>::quiet_NaN();
  s.time_to_converge_s = std::numeric_limits<double>::quiet_NaN();
  s.switch_count = 3;
  s.sim_time_s = 7.5;
  s.wall_time_s = 2.0;
  s.outage.unavailable_intervals = {{1.0, 2.5}, {6.0, 7.5}};
  s.unavailable_reasons[cam::UnavailableReason::kEdgeCheck] = 4;
  return s;
}

std::string ErrorOf(const nlohmann::json& j) {
  try {
    ReadSummary(j, "run/summary.json");
  } catch (const vfg::Error& e) {
    return e.what();
  }
  return "";
}

TEST(SummaryJson, RoundTripsWhatTheReadersUse) {
  const nlohmann::json j = SummaryToJson(Example());
  EXPECT_EQ(j["schema_version"], kSummarySchemaVersion);
  EXPECT_EQ(j["unavailable_reasons"]["edge_check"], 4);
  EXPECT_EQ(j["trace_mode_codes"]["1"], "virtual_frame");
  EXPECT_EQ(j["trace_unavailable_reason_codes"]["3"], "recovering");
  EXPECT_EQ(j["trace_unavailable_reason_codes"]["11"], "no_tag");
  const EpisodeSummary r = ReadSummary(j, "x");
  EXPECT_EQ(r.status, RunStatus::kDropped);
  EXPECT_EQ(r.final_position_error_m, 0.012);
  EXPECT_TRUE(std::isnan(r.final_attitude_error_deg));
  EXPECT_EQ(r.switch_count, 3);
  ASSERT_EQ(r.outage.unavailable_intervals.size(), 2u);
  EXPECT_EQ(r.outage.unavailable_intervals[1].second, 7.5);
  const EpisodeSummary error = ReadSummary(ErrorSummaryJson("child crashed"), "x");
  EXPECT_EQ(error.status, RunStatus::kError);
  EXPECT_EQ(error.status_detail, "child crashed");
  EXPECT_TRUE(std::isnan(error.final_position_error_m));
}

// Every field of the summary set to a value unlike its default.
EpisodeSummary Full() {
  EpisodeSummary s = Example();
  s.grasp_kept = false;
  s.final_attitude_error_deg = 2.5;
  s.time_to_converge_s = 4.25;
  s.min_dr_m = 0.004;
  s.max_dr_m = 0.009;
  s.real_time_factor = 3.75;
  s.physics_steps = 15000;
  s.control_steps = 7501;
  s.slip_steps = 12;
  s.max_tangential_over_normal = 0.7;
  s.equilibrium = {{4.4, 6.0, 6.1}, {4.5, 6.1, 6.2}, {3.4, 6.6, 6.6}, {0.07, 0.02, 0.2}, 1e-8, 0.3};
  s.controller = "paper";
  s.outage.position_error_at_loss_m = 0.03;
  s.outage.position_error_at_recovery_m = 0.04;
  s.outage.max_position_error_during_outage_m = 0.07;
  s.outage.max_loss_torque_jump_ratio = 0.5;
  s.outage.max_recovery_torque_jump_ratio = 0.25;
  s.outage.longest_outage_s = 1.5;
  s.camera_frames = 225;
  s.valid_frames = 200;
  s.capture_extents = {{CaptureExtent::kRegion, 150}, {CaptureExtent::kPeriodicCheck, 75}};
  s.region_pixels = 123456;
  s.overlapped_frames = 220;
  CameraStats left{"left", CameraRole::kEstimate, 225, 200, {}, 180};
  left.unavailable_reasons[cam::UnavailableReason::kNoTag] = 25;
  s.cameras = {left, {"top", CameraRole::kRecord, 225, 0, {}, 0}};
  s.stage_times = {1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0};
  return s;
}

TEST(SummaryJson, WrittenThenReadGivesEveryFieldBack) {
  const EpisodeSummary full = Full();
  const nlohmann::json written = SummaryToJson(full);
  // The fixture sets every key the list writes to a value unlike the default (but the version
  // and the legends, which are no fields of the summary).
  const nlohmann::json defaults = SummaryToJson(EpisodeSummary{});
  for (const auto& item : written.items()) {
    if (item.key() == "schema_version" || item.key().find("_codes") != std::string::npos) continue;
    EXPECT_NE(item.value(), defaults.value(item.key(), nlohmann::json())) << item.key();
  }
  const EpisodeSummary read = ReadSummary(written, "x");
  EXPECT_EQ(SummaryToJson(read), written);
  EXPECT_EQ(read.stage_times.camera_wait, 8.0);
  EXPECT_EQ(read.equilibrium.balance_force_N[0], 3.4);
  ASSERT_EQ(read.cameras.size(), 2u);
  EXPECT_EQ(read.cameras[0].unavailable_reasons.at(cam::UnavailableReason::kNoTag), 25);
  EXPECT_EQ(read.cameras[1].role, CameraRole::kRecord);
  EXPECT_EQ(read.capture_extents.at(CaptureExtent::kPeriodicCheck), 75);
  EXPECT_EQ(read.outage.max_loss_torque_jump_ratio, 0.5);
  EXPECT_EQ(read.physics_steps, 15000);
}

TEST(SummaryJson, AnOlderSchemaVersionIsRefusedNamingBothVersions) {
  nlohmann::json j = SummaryToJson(Example());
  j["schema_version"] = kSummarySchemaVersion - 1;
  EXPECT_EQ(ErrorOf(j),
            "run/summary.json: schema_version 0 (this vfgrasp reads 1): written by an older "
            "vfgrasp; run it again with this one");
  j = ErrorSummaryJson("child crashed");
  j["schema_version"] = kSummarySchemaVersion - 1;
  EXPECT_NE(ErrorOf(j).find("schema_version 0 (this vfgrasp reads 1)"), std::string::npos);
}

TEST(SummaryJson, NestedKeysAreNamedByTheirPath) {
  nlohmann::json j = SummaryToJson(Full());
  j["stage_wall_time_s"].erase("render");
  EXPECT_EQ(ErrorOf(j),
            "run/summary.json: key 'stage_wall_time_s.render' is missing (written by another "
            "vfgrasp version?)");
  j = SummaryToJson(Full());
  j["cameras"][1]["role"] = "watch";
  EXPECT_EQ(ErrorOf(j),
            "run/summary.json: key 'cameras[1].role' must be one of estimate | record, got "
            "'watch'");
  j = SummaryToJson(Full());
  j["capture_extents"]["region"] = 1.5;
  EXPECT_EQ(ErrorOf(j), "run/summary.json: key 'capture_extents' must be a whole number, got 1.5");
}

TEST(SummaryJson, AMissingKeyIsAClearErrorNotADefault) {
  for (const char* key : {"status", "switch_count", "sim_time_s", "unavailable_intervals",
                          "final_position_error_m", "grasp_kept"}) {
    nlohmann::json j = SummaryToJson(Example());
    j.erase(key);
    EXPECT_EQ(ErrorOf(j), std::string("run/summary.json: key '") + key +
                              "' is missing (written by another vfgrasp version?)");
  }
  nlohmann::json j = SummaryToJson(Example());
  j.erase("schema_version");
  EXPECT_EQ(ErrorOf(j),
            "run/summary.json: no schema_version (this vfgrasp reads 1): written by an older "
            "vfgrasp; run it again with this one");
}

TEST(SummaryJson, WrongTypesUnknownStatusesAndOtherVersionsAreRefused) {
  nlohmann::json j = SummaryToJson(Example());
  j["switch_count"] = "three";
  EXPECT_EQ(ErrorOf(j), "run/summary.json: key 'switch_count' must be a number, got \"three\"");
  j = SummaryToJson(Example());
  j["status"] = "fine";
  EXPECT_EQ(ErrorOf(j),
            "run/summary.json: key 'status' must be one of ok | diverged | dropped | error, got "
            "'fine'");
  j = SummaryToJson(Example());
  j["schema_version"] = kSummarySchemaVersion + 1;
  EXPECT_NE(ErrorOf(j).find("schema_version 2 (this vfgrasp reads 1)"), std::string::npos);
  EXPECT_EQ(ErrorOf(nlohmann::json::array()), "run/summary.json: not a JSON object");
}

}  // namespace
}  // namespace vfg::cosim
