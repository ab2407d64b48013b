#pragma once
// Generates a dataset into a folder: the BOP model and camera files, then every episode as one
// scene, on `workers` threads (each with its own Episode, renderers and labeler), then
// vfgrasp_dataset.json. The bytes written depend only on the dataset file (and the vfgrasp
// version string given), never on the number of workers, the order episodes finish in, or how
// the episodes were split into shards (dataset_folder.h: shards may share one folder).

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "core/shard.h"
#include "dataset/dataset_config.h"
#include "dataset/dataset_folder.h"
#include "dataset/episode_record.h"

namespace vfg::dataset {

/// Wall-clock seconds spent per stage, summed over workers (not written to the dataset).
struct GenerationTimes {
  double loop = 0.0;   ///< physics, control, the camera's render and the detector
  double label = 0.0;  ///< object-only render, BOP images, tag and pose labels
  double write = 0.0;  ///< PNG encoding and JSON
};

struct GenerationSummary {
  std::vector<EpisodeResult> episodes;  ///< those run now, by episode index (episode_record.h)
  int already_there = 0;                ///< episodes of the shard found committed
  bool complete = false;                ///< every episode of the dataset is in, manifest written
  std::int64_t frames = 0;
  std::int64_t truncated_frames = 0;  ///< frames whose object reached the image border
  double wall_time_s = 0.0;
  GenerationTimes times;
};

struct GenerateOptions {
  int workers = 1;
  /// Run only this shard's episodes; those already committed in the folder are kept.
  Shard shard;
  /// Written into vfgrasp_dataset.json (the caller's version string).
  std::string version;
  /// Called (from worker threads, one at a time) with the simulated seconds done over all
  /// episodes and the frames written so far.
  std::function<void(double sim_s_done, std::int64_t frames)> progress;
  /// Called once before the first episode with how many episodes will run.
  std::function<void(int episodes_to_run)> on_start;
};

/// Writes the files every scene shares and the plan into `dir`, or checks those already there
/// (dataset_folder.h). Returns the plan.
DatasetPlan PrepareDataset(const DatasetConfig& config, const std::filesystem::path& dir,
                           const std::string& version);

/// Writes the dataset (the shard's episodes) into `dir`, created if needed: empty, or a folder
/// that shards of the same dataset file write (dataset_folder.h). Validates `config` first
/// (DatasetConfig::Validate: a config built in code is checked as a file is). Throws vfg::Error (or
/// ConfigError for an episode whose overrides do not make a valid scenario).
GenerationSummary GenerateDataset(const DatasetConfig& config, const std::filesystem::path& dir,
                                  const GenerateOptions& options);

}  // namespace vfg::dataset
