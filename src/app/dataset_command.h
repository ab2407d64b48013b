#pragma once
// `vfgrasp dataset DATASET.yaml [--out DIR] [--workers N] [--quiet]`
// `vfgrasp bench dataset [--config FILE] [--episodes N] [--duration S] [--every K]
//                        [--workers 1,2] [--out DIR]`
//
// The CLI layer of src/dataset. Bad input throws vfg::ConfigError / vfg::Error, as the other
// commands do (main turns them into exit code 2).

#include <filesystem>
#include <optional>
#include <vector>

namespace vfg::app {

struct DatasetOptions {
  std::filesystem::path config;              ///< the dataset YAML file
  std::optional<std::filesystem::path> out;  ///< default results/<dataset name>/
  int workers = 1;                           ///< episodes run in parallel (threads)
  bool quiet = false;                        ///< no progress line or final report
  bool force = false;  ///< replace an --out folder that is not a previous result of this command
};

/// Generates the dataset into a staging folder that replaces `out` when complete (an
/// interrupted run leaves nothing that looks like a dataset). Returns 0.
int DatasetCommand(const DatasetOptions& options);

struct BenchDatasetOptions {
  std::filesystem::path config;              ///< default experiments/dataset.yaml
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

}  // namespace vfg::app
