#pragma once
// `vfgrasp sweep SWEEP.yaml [--out DIR] [--workers N] [--shard i/N] [--smoke]
//                            [--slurm [--tasks N] ...]` and `vfgrasp merge DIR... [--out DIR]`.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "app/command.h"
#include "app/slurm_submit.h"
#include "run/plot.h"

namespace vfg::app {

struct SweepOptions {
  std::filesystem::path sweep;
  std::optional<std::filesystem::path> out;  ///< default results/<sweep name>[_smoke]/
  int workers = 1;
  std::optional<std::string> shard;  ///< "i/N" (0-based i); none: all episodes
  bool smoke = false;
  bool quiet = false;
  bool no_retry = false;  ///< on resume, keep episodes that ended in "error"
  SlurmOptions slurm;     ///< submit as a Slurm array instead of running here
};

/// Runs (resumes) a sweep; writes results.csv, and report.md with plots once every episode of
/// the sweep is finished. With --slurm, submits the unfinished shards as a job array instead.
/// Returns 0, 130 when interrupted, 2 for bad input.
int SweepCommand(const SweepOptions& options);

struct MergeOptions {
  std::vector<std::filesystem::path> shards;
  std::optional<std::filesystem::path> out;  ///< default: the first shard folder
  bool quiet = false;
};

/// Joins shard folders of one sweep (results.csv and the report) or of one dataset (the
/// manifest once every scene is in).
int MergeCommand(const MergeOptions& options);

struct BenchSweepOptions {
  std::filesystem::path sweep = run::SourceRoot() / "experiments" / "occlusion_sweep.yaml";
  int episodes = 8;          ///< spread over the sweep's list
  double duration_s = 10.0;  ///< per episode
};

/// Episodes per minute of a sweep with 1 and 2 workers (runs into temporary folders).
int BenchSweepCommand(const BenchSweepOptions& options);

struct BenchSweepCheckOptions {
  std::filesystem::path base = run::SourceRoot() / "experiments" / "fig4.yaml";
  int episodes = 10000;  ///< the grid checked (4 controllers x outage lengths x noise)
};

/// How long loading and checking a sweep takes: a grid of `episodes` distinct episodes over
/// `base` (every one checked), and the refusal of a 10^6-episode grid (over kMaxSweepEpisodes).
/// Writes its sweep files into a temporary folder and removes it.
int BenchSweepCheckCommand(const BenchSweepCheckOptions& options);

/// Register `vfgrasp sweep` and `vfgrasp merge` on `app`, `vfgrasp bench sweep` and
/// `bench sweep-check` on `bench` (the arguments bound to their options structs).
void AddSweepCommand(CLI::App& app, CommandRun* chosen);
void AddMergeCommand(CLI::App& app, CommandRun* chosen);
void AddBenchSweepCommand(CLI::App& bench, CommandRun* chosen);
void AddBenchSweepCheckCommand(CLI::App& bench, CommandRun* chosen);

}  // namespace vfg::app
