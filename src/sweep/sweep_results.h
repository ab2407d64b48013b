#pragma once
// The results of a sweep: one row per finished episode (its parameters and metrics), written as
// results.csv; merging shards run into different folders.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "cosim/summary_json.h"
#include "sweep/sweep_config.h"

namespace vfg::sweep {

struct EpisodeResult {
  EpisodeSpec spec;
  cosim::SummaryRecord summary;  ///< its summary.json
  double unavailable_total_s = 0.0;
  bool reacquired = true;                  ///< every outage ended before the run did
  std::optional<double> reacquire_time_s;  ///< longest outage that ended [s]
};

/// Reads the finished episodes among `episodes` from `out` (unfinished ones are left out).
std::vector<EpisodeResult> CollectResults(const std::filesystem::path& out,
                                          const std::vector<EpisodeSpec>& episodes);

/// results.csv: index, id, block, every parameter, then the metrics; wall time last (it is the
/// only column that depends on the machine's load). Written atomically.
void WriteResultsCsv(const std::filesystem::path& file, const std::vector<std::string>& parameters,
                     const std::vector<EpisodeResult>& results);

/// sweep.json: the sweep's name, file, base scenario and the list of episode ids (what merge
/// checks shards against).
void WriteSweepManifest(const std::filesystem::path& out, const SweepConfig& config,
                        const std::vector<EpisodeSpec>& episodes, const std::string& version);

/// Checks that each episode folder of the shard folders that MergeShards would copy reads whole:
/// its params.json is a JSON object with an id and its summary.json a JSON object. Throws
/// vfg::Error naming the first file that is missing or not (call it before anything is written).
void CheckShardEpisodes(const std::vector<std::filesystem::path>& shards);

/// Copies the finished episodes of each shard folder into `out` (which may be one of them).
/// Throws vfg::Error if the shards are of different sweeps or disagree about an episode.
/// Returns the sweep file recorded in the shards.
std::filesystem::path MergeShards(const std::vector<std::filesystem::path>& shards,
                                  const std::filesystem::path& out);

}  // namespace vfg::sweep
