#pragma once
// How one episode of a dataset went: its scene's scene_episode.json, and (its Essential()
// fields) the episode's line in the manifest, vfgrasp_dataset.json.

#include <cstdint>
#include <string>
#include <vector>

#include "core/record_fields.h"
#include "cosim/episode.h"

namespace vfg::dataset {

/// Version of scene_episode.json's layout (its `schema_version`). 2: unavailable_reasons is an
/// object of counts keyed by the reason's name; the files before it (version 1, no
/// schema_version) wrote [[reason value, count], ...].
inline constexpr int kSceneEpisodeSchemaVersion = 2;

struct EpisodeResult {
  int episode = 0;
  int scene_id = 0;
  std::uint64_t seed = 0;     ///< the episode's scenario seed and image-noise seed
  std::string base_scenario;  ///< as the dataset file gives it
  std::vector<std::string> overrides;
  cosim::EpisodeSummary summary;      ///< the run's summary (status, frames, ...)
  int frames = 0;                     ///< images written
  std::int64_t truncated_images = 0;  ///< images whose object reached the image border
  int save_every_k_frames = 1;
  std::vector<std::string> cameras;  ///< the rig's cameras, by name

  // scene_episode.json's fields, one line each (core/record_fields.h).
  template <class Self, class V>
  static void Fields(Self& r, V& v) {
    v.Version("schema_version", kSceneEpisodeSchemaVersion);  // not in the manifest's lines
    v("episode", r.episode, Essential());
    v("scene_id", r.scene_id, Essential());
    v("seed", r.seed);
    v("base_scenario", r.base_scenario);
    v("overrides", r.overrides);
    v("status", r.summary.status, Essential());
    v("status_detail", r.summary.status_detail);
    v("grasp_kept", r.summary.grasp_kept);
    v("sim_time_s", r.summary.sim_time_s, Essential());
    v("camera_frames", r.summary.camera_frames, Essential());
    v("valid_frames", r.summary.valid_frames);
    v("unavailable_reasons", r.summary.unavailable_reasons);
    v("switch_count", r.summary.switch_count);
    v("images", r.frames, Essential());
    v("truncated_images", r.truncated_images);
    v("save_every_k_frames", r.save_every_k_frames);
    v("cameras", r.cameras);
  }
};

}  // namespace vfg::dataset
