#pragma once
// JSON forms of a run's summary and of its resolved scenario (for summary.json, manifest.json).

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "cosim/episode.h"
#include "cosim/scenario.h"

namespace vfg::cosim {

/// Version of summary.json's layout (its `schema_version`); raised when a key changes meaning
/// or goes away.
inline constexpr int kSummarySchemaVersion = 1;

/// summary.json: status, grasp_kept, errors, dr range, timing, equilibrium check.
nlohmann::json SummaryToJson(const EpisodeSummary& s);

/// summary.json of a run that could not produce one (a sweep's failed child): status "error".
nlohmann::json ErrorSummaryJson(const std::string& detail);

/// What readers of summary.json (sweep, merge) use, read back strictly.
struct SummaryRecord {
  RunStatus status = RunStatus::kError;
  std::string status_detail;
  bool grasp_kept = false;
  /// null in the file (not finite) -> nullopt.
  std::optional<double> final_position_error_m, final_attitude_error_deg, time_to_converge_s,
      position_error_at_recovery_m, max_position_error_during_outage_m;
  int switch_count = 0;
  double sim_time_s = 0.0, wall_time_s = 0.0;
  std::vector<std::pair<double, double>> unavailable_intervals;  ///< [t0, t1] [s]
};

/// Reads a parsed summary.json (`file` names it in errors). An error summary needs only status
/// and status_detail; any other needs every key of SummaryRecord. A missing key, a wrong type,
/// an unknown status or another schema_version throws vfg::Error naming the file and the key.
SummaryRecord ReadSummary(const nlohmann::json& j, const std::string& file);

/// The scenario with every default filled in, as it was run.
nlohmann::json ScenarioToJson(const Scenario& s);

/// A number, or null if it is not finite (JSON has no NaN).
nlohmann::json NumberOrNull(double v);

}  // namespace vfg::cosim
