#pragma once
// Runs a sweep's episodes as child processes (`vfgrasp run ... --set ...`), several at a time,
// each into OUT/episodes/<index>/. Crash-safe and resumable: an episode counts as finished once
// its params.json is written (atomically, after the child committed its results); re-running
// skips finished episodes; a child that fails or crashes is recorded with status "error" and run
// again on resume (unless retry_errors is off); on SIGINT/SIGTERM no new episode starts, the
// running ones are stopped and left unfinished — also when a child is the first to get the
// signal (a child ended by SIGTERM, SIGINT or SIGHUP stops the sweep the same way). Children
// die with the sweep: each is started
// with PR_SET_PDEATHSIG = SIGKILL (and exits at once if the sweep died before that took effect),
// so a sweep killed with SIGKILL leaves no `vfgrasp run` behind to commit an episode folder.
// Each episode is its own process, so its result depends only on its parameters and seed.

#include <atomic>
#include <filesystem>
#include <functional>
#include <vector>

#include "core/shard.h"
#include "sweep/sweep_config.h"

namespace vfg::sweep {

struct RunnerOptions {
  std::filesystem::path executable;  ///< the vfgrasp binary
  std::filesystem::path out;
  int workers = 1;
  Shard shard;  ///< run only the episodes this shard owns (by position in the list)
  /// Run episodes recorded as "error" by an earlier run again (their folders are replaced).
  bool retry_errors = true;
  /// Extra overrides for every episode (e.g. a lower trace rate).
  std::vector<std::string> extra_overrides = {"output.trace_rate_hz=10", "output.plot=false"};
};

struct RunProgress {
  int total = 0;     ///< episodes of this shard
  int finished = 0;  ///< including those found finished from an earlier run
  int failed = 0;    ///< status "error" (child failed or crashed)
  int skipped = 0;   ///< found finished at start
};

struct RunReport {
  RunProgress progress;
  bool interrupted = false;
};

/// Runs (the shard's part of) `episodes`; `on_progress` is called after each episode.
RunReport RunEpisodes(const SweepConfig& config, const std::vector<EpisodeSpec>& episodes,
                      const RunnerOptions& options,
                      const std::function<void(const RunProgress&)>& on_progress = {});

/// Folder of episode `index` under `out`.
std::filesystem::path EpisodeDir(const std::filesystem::path& out, int index);

/// True if the episode's folder holds a finished run of exactly this episode: its params.json has
/// the episode's id, or (written before content ids, without "id_scheme") one of its legacy ids.
bool IsFinished(const std::filesystem::path& out, const EpisodeSpec& e);

/// Checks the folders of the shard's episodes under `out` before anything is written: throws
/// vfg::Error naming the first that holds another episode (the sweep file or base changed).
/// Then rewrites the params.json of finished episodes recorded with a legacy id with the current
/// id (the one migration of folders written before content ids). Returns how many it rewrote.
int AdoptEpisodeFolders(const std::filesystem::path& out, const std::vector<EpisodeSpec>& episodes,
                        const Shard& shard);
/// True if the episode is finished with status "error" (the child failed or crashed).
bool FinishedWithError(const std::filesystem::path& out, const EpisodeSpec& e);

/// Set by the SIGINT/SIGTERM handler RunEpisodes installs (tests may set it too).
std::atomic<bool>& InterruptFlag();

}  // namespace vfg::sweep
