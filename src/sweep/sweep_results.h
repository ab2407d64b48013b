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

/// One row of results.csv: the episode, its parameters and its metrics.
struct EpisodeResult {
  EpisodeSpec spec;
  cosim::EpisodeSummary summary;  ///< its summary.json
  double unavailable_total_s = 0.0;
  bool reacquired = true;                  ///< every outage ended before the run did
  std::optional<double> reacquire_time_s;  ///< longest outage that ended [s]

  // The columns, one line each: name, member, format (core/record_fields.h; numbers {:.9g}).
  template <class Self, class V>
  static void Fields(Self& r, V& v) {
    v("index", r.spec.index);
    v("id", r.spec.id);
    v("block", r.spec.block);
    v.Columns(r.spec.parameters);  // one column per sweep parameter
    v("status", r.summary.status);
    v("grasp_kept", r.summary.grasp_kept);
    v("final_position_error_m", r.summary.final_position_error_m);
    v("final_attitude_error_deg", r.summary.final_attitude_error_deg);
    v("time_to_converge_s", r.summary.time_to_converge_s);
    v("position_error_at_recovery_m", r.summary.outage.position_error_at_recovery_m);
    v("max_position_error_during_outage_m", r.summary.outage.max_position_error_during_outage_m);
    v("unavailable_total_s", r.unavailable_total_s);
    v("reacquired", r.reacquired);
    v("reacquire_time_s", r.reacquire_time_s);
    v("switch_count", r.summary.switch_count);
    v("sim_time_s", r.summary.sim_time_s);
    v("wall_time_s", r.summary.wall_time_s, CsvNumber("{:.4f}"));  // last: the machine's load
  }
};

/// Reads the finished episodes among `episodes` from `out` (unfinished ones are left out).
std::vector<EpisodeResult> CollectResults(const std::filesystem::path& out,
                                          const std::vector<EpisodeSpec>& episodes);

/// results.csv: a header and one row per result (EpisodeResult::Fields). Written atomically.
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
