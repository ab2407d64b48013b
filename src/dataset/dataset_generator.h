#pragma once
// Generates a dataset into a folder: the BOP model and camera files, then every episode as one
// scene, on `workers` threads (each with its own Episode, renderers and labeler), then
// vfgrasp_dataset.json. The bytes written depend only on the dataset file (and the vfgrasp
// version string given), never on the number of workers or the order episodes finish in.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "dataset/dataset_config.h"

namespace vfg::dataset {

/// How one episode went.
struct EpisodeResult {
  int episode = 0;
  int scene_id = 0;
  std::string status;  ///< cosim::RunStatus name
  std::string status_detail;
  int frames = 0;                  ///< images written
  std::int64_t camera_frames = 0;  ///< frames the camera took
  double sim_time_s = 0.0;
};

/// Wall-clock seconds spent per stage, summed over workers (not written to the dataset).
struct GenerationTimes {
  double loop = 0.0;   ///< physics, control, the camera's render and the detector
  double label = 0.0;  ///< object-only render, BOP images, tag and pose labels
  double write = 0.0;  ///< PNG encoding and JSON
};

struct GenerationSummary {
  std::vector<EpisodeResult> episodes;  ///< by episode index
  std::int64_t frames = 0;
  std::int64_t truncated_frames = 0;  ///< frames whose object reached the image border
  double wall_time_s = 0.0;
  GenerationTimes times;
};

struct GenerateOptions {
  int workers = 1;
  /// Written into vfgrasp_dataset.json (the caller's version string).
  std::string version;
  /// Called (from worker threads, one at a time) with the simulated seconds done over all
  /// episodes and the frames written so far.
  std::function<void(double sim_s_done, std::int64_t frames)> progress;
};

/// Writes the dataset into `dir` (created if needed; should be empty). Validates `config` first
/// (DatasetConfig::Validate: a config built in code is checked as a file is). Throws vfg::Error (or
/// ConfigError for an episode whose overrides do not make a valid scenario).
GenerationSummary GenerateDataset(const DatasetConfig& config, const std::filesystem::path& dir,
                                  const GenerateOptions& options);

}  // namespace vfg::dataset
