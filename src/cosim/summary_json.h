#pragma once
// JSON forms of a run's summary and of its resolved scenario (for summary.json, manifest.json).

#include <nlohmann/json.hpp>
#include <string>

#include "cosim/episode.h"
#include "cosim/scenario.h"

namespace vfg::cosim {

/// summary.json: the fields EpisodeSummary::Fields lists (cosim/episode.h).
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
