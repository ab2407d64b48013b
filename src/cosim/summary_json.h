#pragma once
// JSON forms of a run's summary and of its resolved scenario (for summary.json, manifest.json).

#include <nlohmann/json.hpp>

#include "cosim/episode.h"
#include "cosim/scenario.h"

namespace vfg::cosim {

/// summary.json: status, grasp_kept, errors, dr range, timing, equilibrium check.
nlohmann::json SummaryToJson(const EpisodeSummary& s);

/// The scenario with every default filled in, as it was run.
nlohmann::json ScenarioToJson(const Scenario& s);

/// A number, or null if it is not finite (JSON has no NaN).
nlohmann::json NumberOrNull(double v);

}  // namespace vfg::cosim
