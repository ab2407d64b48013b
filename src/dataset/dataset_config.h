#pragma once
// A dataset: closed-loop episodes of one base scenario, each with its own seeded randomisation,
// rendered and labelled in the BOP format (README.md in this folder). One YAML file describes
// it completely; unknown keys and impossible values are ConfigErrors naming file, line and key.
//
// YAML (every randomize block optional; absent = that field keeps the base scenario's value):
//   name, base_scenario (path relative to this file), set: ["key.path=value", ...], seed,
//   episodes, duration_s, save_every_k_frames, skip_first_s, split, first_scene_id,
//   depth_scale, png_compression,
//   outcome: {tag_max_translation_error_mm, tag_max_rotation_error_deg,
//             pose_max_translation_error_mm, pose_max_rotation_error_deg, min_visible_fraction}
//   randomize:
//     target: {position_offset_m: [x, y, z], rotation_deg, seed}
//     camera: {position_offset_m: [x, y, z], rotation_deg, seed}
//     light: {direction_deg, intensity: [lo, hi], seed}
//     background: {color_min: [r, g, b], color_max: [r, g, b], seed}
//     backdrop: {probability, distance_m: [lo, hi], tiles: [nu, nv], colors, color_min,
//                color_max, margin, seed}
//     occluders: {count: [lo, hi], size_min: [x, y, z], size_max: [x, y, z], speed_m_s: [lo, hi],
//                 sight_fraction: [lo, hi], crossing_fraction: [lo, hi], color_min, color_max,
//                 seed}
//     noise: {sigma: [lo, hi], seed}
//     blur: {probability, subframes: [lo, hi], exposure_s: [lo, hi], seed}

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/config_node.h"
#include "cosim/scenario.h"

namespace vfg::dataset {

/// A closed interval [lo, hi] that a value is drawn from uniformly.
struct Interval {
  double lo = 0.0;
  double hi = 0.0;
};

/// Every randomisation block has its own generator: seeded from `seed` (the dataset's seed
/// unless given), the episode index and the block, so that one block's draws do not change when
/// another is added, removed or edited.
/// A pose jitter: the controller's goal (x_d += offset, R_d = R_d Rot) or the camera's mount
/// (position += offset in the mount's parent frame, turned about an axis of the camera frame).
struct PoseRandomization {
  Eigen::Vector3d position_offset_m = Eigen::Vector3d::Zero();  ///< U(-a, a) per axis
  double rotation_deg = 0.0;  ///< a rotation about a uniform axis by U(0, a)
  std::uint64_t seed = 1;
};
struct LightRandomization {
  double direction_deg = 0.0;  ///< the light direction turned by U(0, a) about a normal axis
  std::optional<Interval> intensity;
  std::uint64_t seed = 1;
};
struct BackgroundRandomization {
  Eigen::Vector3d color_min = Eigen::Vector3d::Zero();
  Eigen::Vector3d color_max = Eigen::Vector3d::Ones();
  std::uint64_t seed = 1;
};
struct BackdropRandomization {
  double probability = 1.0;       ///< of an episode having a backdrop
  Interval distance_m{2.5, 4.0};  ///< along the camera's optical axis
  int tiles_u = 16, tiles_v = 12;
  int colors = 8;
  Eigen::Vector3d color_min = Eigen::Vector3d::Constant(0.05);
  Eigen::Vector3d color_max = Eigen::Vector3d::Constant(0.95);
  /// The wall is `margin` times the field of view at its distance.
  double margin = 1.6;
  std::uint64_t seed = 1;
};
struct OccluderRandomization {
  int count_min = 0, count_max = 1;
  Eigen::Vector3d size_min = Eigen::Vector3d(0.1, 0.02, 0.1);  ///< full extents [m]
  Eigen::Vector3d size_max = Eigen::Vector3d(0.4, 0.05, 0.4);
  Interval speed_m_s{0.1, 0.4};
  /// Where the occluder crosses the line of sight, as a fraction of the camera-object distance.
  Interval sight_fraction{0.3, 0.8};
  /// When it crosses, as a fraction of the episode's duration.
  Interval crossing_fraction{0.1, 0.9};
  Eigen::Vector3d color_min = Eigen::Vector3d::Constant(0.1);
  Eigen::Vector3d color_max = Eigen::Vector3d::Constant(0.9);
  std::uint64_t seed = 1;
};
struct NoiseRandomization {
  Interval sigma{0.0, 0.0};  ///< Gaussian pixel noise [grey levels]
  std::uint64_t seed = 1;
};
struct BlurRandomization {
  double probability = 1.0;  ///< of an episode having motion blur (else none)
  int subframes_min = 2, subframes_max = 4;
  Interval exposure_s{0.004, 0.012};
  std::uint64_t seed = 1;
};

struct Randomization {
  std::optional<PoseRandomization> target;
  std::optional<PoseRandomization> camera;
  std::optional<LightRandomization> light;
  std::optional<BackgroundRandomization> background;
  std::optional<BackdropRandomization> backdrop;
  std::optional<OccluderRandomization> occluders;
  std::optional<NoiseRandomization> noise;
  std::optional<BlurRandomization> blur;
};

/// Thresholds of the detector-outcome labels (README.md, "Detector outcomes").
struct OutcomeThresholds {
  /// A detected tag whose single-tag pose is within both of these is `correct`, else `corrupted`.
  double tag_max_translation_error_mm = 10.0;
  double tag_max_rotation_error_deg = 5.0;
  /// An accepted object pose within both of these is `correct`, else `corrupted`.
  double pose_max_translation_error_mm = 5.0;
  double pose_max_rotation_error_deg = 2.0;
  /// A tag facing the camera with at least this part of its black square unoccluded and in the
  /// image should be detected (`missed` if not); the frame should give a pose if one such tag is
  /// in view.
  double min_visible_fraction = 0.99;
};

struct DatasetConfig {
  std::filesystem::path file;
  std::string name;
  std::filesystem::path base_scenario;
  std::string base_scenario_text;  ///< as the file gives it (relative to the file)
  /// Overrides applied to every episode before the randomisation ("key.path=value").
  std::vector<std::string> fixed_overrides;
  /// The base scenario with the fixed overrides (what the randomisation starts from).
  cosim::Scenario base;
  std::uint64_t seed = 1;
  int episodes = 1;
  /// Simulated seconds per episode (absent: the base scenario's duration).
  std::optional<double> duration_s;
  /// Every k-th camera frame is written (from frame 0 on).
  int save_every_k_frames = 1;
  /// Frames captured before this time are not written [s].
  double skip_first_s = 0.0;
  std::string split = "train";
  int first_scene_id = 0;
  /// Depth PNG unit [mm]: depth in mm = value * depth_scale (BOP's convention).
  double depth_scale = 0.1;
  /// PNG encoder settings, the same for every image: -1 = OpenCV's fast path (SUB filter, zlib
  /// level 1, RLE strategy), 0-9 = that zlib level with libpng's adaptive filters.
  int png_compression = -1;
  OutcomeThresholds outcome;
  Randomization randomize;

  /// The episodes' duration.
  double EpisodeDuration() const { return duration_s ? *duration_s : base.duration_s; }
};

/// Loads and validates a dataset file and its base scenario (ConfigError with file, line, key).
/// `overrides` ("key.path=value") change the dataset file's own fields (tests, benchmarks).
DatasetConfig LoadDatasetConfig(const std::filesystem::path& file,
                                const std::vector<std::string>& overrides = {});

/// Parses an already loaded dataset node.
DatasetConfig ParseDatasetConfig(const vfg::ConfigNode& root);

}  // namespace vfg::dataset
