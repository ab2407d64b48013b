#pragma once
// `vfgrasp dataset DATASET.yaml [--out DIR] [--workers N] [--shard i/N] [--quiet]
//                                [--slurm [--tasks N] ...]`
// `vfgrasp bench dataset [--config FILE] [--episodes N] [--duration S] [--every K]
//                        [--workers 1,2] [--out DIR]`
//
// The CLI layer of src/dataset. Bad input throws vfg::ConfigError / vfg::Error, as the other
// commands do (main turns them into exit code 2).

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "app/command.h"
#include "app/slurm_submit.h"
#include "run/plot.h"

namespace vfg::app {

struct DatasetOptions {
  std::filesystem::path config;              ///< the dataset YAML file
  std::optional<std::filesystem::path> out;  ///< default results/<dataset name>/
  int workers = 1;                           ///< episodes run in parallel (threads)
  bool quiet = false;                        ///< no progress line or final report
  bool force = false;  ///< replace an --out folder that is not a previous result of this command
  /// "i/N": run the episodes with index i mod N into a shared folder
  std::optional<std::string> shard;
  SlurmOptions slurm;  ///< submit as a Slurm array instead of running here
};

/// Generates the dataset into a staging folder that replaces `out` when complete (an
/// interrupted run leaves nothing that looks like a dataset). With --shard, writes the shard's
/// episodes into `out` shared with the other shards (dataset/dataset_folder.h; resumes; the
/// manifest appears with the last scene). With --slurm, submits the unfinished shards as a job
/// array. Returns 0.
int DatasetCommand(const DatasetOptions& options);

/// `vfgrasp merge` of dataset folders: copies the shards' scenes into `out` (default: the first
/// folder) and writes the manifest once every scene is in. Returns 0 when complete, else 1.
int MergeDatasetCommand(const std::vector<std::filesystem::path>& shards,
                        const std::optional<std::filesystem::path>& out, bool quiet);

struct BenchDatasetOptions {
  std::filesystem::path config = run::SourceRoot() / "experiments" / "dataset.yaml";
  int episodes = 4;                          ///< episodes per timing (overrides the file's)
  double duration_s = 4.0;                   ///< simulated seconds per episode
  std::optional<int> save_every_k_frames;    ///< default: the file's
  std::vector<int> workers = {1, 2};         ///< one timing per entry
  std::optional<std::filesystem::path> out;  ///< writes bench_dataset.json there
};

/// Frames written per second (RGB, depth, mask, mask_visib and all labels) for each worker
/// count, with the stage split; checks that every worker count wrote the same bytes. Returns 0
/// (1 if the datasets differ).
int BenchDatasetCommand(const BenchDatasetOptions& options);

/// Register `vfgrasp dataset` on `app` and `vfgrasp bench dataset` on `bench` (the arguments
/// bound to their options structs).
void AddDatasetCommand(CLI::App& app, CommandRun* chosen);
void AddBenchDatasetCommand(CLI::App& bench, CommandRun* chosen);

}  // namespace vfg::app
