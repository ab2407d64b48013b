// summary.json written and read back: a schema version, every key the readers need, and clear
// errors (never defaults) for a missing key, a wrong type, an unknown status or another version.

#include "cosim/summary_json.h"

#include <gtest/gtest.h>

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
  const SummaryRecord r = ReadSummary(j, "x");
  EXPECT_EQ(r.status, RunStatus::kDropped);
  EXPECT_EQ(r.final_position_error_m, 0.012);
  EXPECT_FALSE(r.final_attitude_error_deg.has_value());
  EXPECT_EQ(r.switch_count, 3);
  ASSERT_EQ(r.unavailable_intervals.size(), 2u);
  EXPECT_EQ(r.unavailable_intervals[1].second, 7.5);
  EXPECT_EQ(ReadSummary(ErrorSummaryJson("child crashed"), "x").status, RunStatus::kError);
}

TEST(SummaryJson, AMissingKeyIsAClearErrorNotADefault) {
  for (const char* key : {"status", "schema_version", "switch_count", "sim_time_s",
                          "unavailable_intervals", "final_position_error_m", "grasp_kept"}) {
    nlohmann::json j = SummaryToJson(Example());
    j.erase(key);
    EXPECT_EQ(ErrorOf(j), std::string("run/summary.json: key '") + key +
                              "' is missing (written by another vfgrasp version?)");
  }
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
