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
//     light: {direction_deg, intensity: [lo, hi], fill_intensity: [lo, hi], seed}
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
#include "core/field_list.h"
#include "core/interval.h"
#include "cosim/scenario.h"

namespace vfg::dataset {

using vfg::Interval;
using vfg::IntRange;

/// Every randomisation block has its own generator: seeded from `seed` (the dataset's seed
/// unless given), the episode index and the block, so that one block's draws do not change when
/// another is added, removed or edited.
using BlockSeed = std::optional<std::uint64_t>;

/// A pose jitter: the controller's goal (x_d += offset, R_d = R_d Rot) or the camera's mount
/// (position += offset in the mount's parent frame, turned about an axis of the camera frame).
struct PoseRandomization {
  Eigen::Vector3d position_offset_m = Eigen::Vector3d::Zero();  ///< U(-a, a) per axis
  double rotation_deg = 0.0;  ///< a rotation about a uniform axis by U(0, a)
  BlockSeed seed;

  template <class Self, class V>
  static void Fields(Self& s, V& v) {
    v("position_offset_m", s.position_offset_m, Between(0, 1, "m"));
    v("rotation_deg", s.rotation_deg, Between(0, 180, "deg"));
    v("seed", s.seed);
  }
};
struct LightRandomization {
  double direction_deg = 0.0;  ///< the key light's direction turned by U(0, a) about a normal axis
  std::optional<Interval> intensity;       ///< the key light's
  std::optional<Interval> fill_intensity;  ///< the fill light's (its direction: the scenario's)
  BlockSeed seed;

  template <class Self, class V>
  static void Fields(Self& s, V& v) {
    v("direction_deg", s.direction_deg, Between(0, 180, "deg"));
    v("intensity", s.intensity, Between(0, 4));
    v("fill_intensity", s.fill_intensity, Between(0, 4));
    v("seed", s.seed);
  }
};
/// Colours drawn per channel from [color_min, color_max] (entries in [0, 1]).
struct ColourRange {
  Eigen::Vector3d color_min = Eigen::Vector3d::Zero();
  Eigen::Vector3d color_max = Eigen::Vector3d::Ones();

  template <class Self, class V>
  static void Fields(Self& s, V& v) {
    v("color_min", s.color_min, Between(0, 1));
    v("color_max", s.color_max, Between(0, 1));
  }
  void Check(FieldChecker& c) const;
};
struct BackgroundRandomization {
  ColourRange colours;
  BlockSeed seed;

  template <class Self, class V>
  static void Fields(Self& s, V& v) {
    ColourRange::Fields(s.colours, v);
    v("seed", s.seed);
  }
  void Check(FieldChecker& c) const { colours.Check(c); }
};
struct BackdropRandomization {
  double probability = 1.0;       ///< of an episode having a backdrop
  Interval distance_m{2.5, 4.0};  ///< along the camera's optical axis
  Eigen::Vector2i tiles{16, 12};  ///< tiles along the rows and the columns
  int colors = 8;
  ColourRange colours{Eigen::Vector3d::Constant(0.05), Eigen::Vector3d::Constant(0.95)};
  /// The wall is `margin` times the field of view at its distance.
  double margin = 1.6;
  BlockSeed seed;

  template <class Self, class V>
  static void Fields(Self& s, V& v) {
    v("probability", s.probability, Between(0, 1));
    v("distance_m", s.distance_m, Above(0, "m"));
    v("tiles", s.tiles, Between(1, 256));
    v("colors", s.colors, Between(1, 64));
    ColourRange::Fields(s.colours, v);
    v("margin", s.margin, Between(1, 10));
    v("seed", s.seed);
  }
  void Check(FieldChecker& c) const { colours.Check(c); }
};
struct OccluderRandomization {
  IntRange count{0, 1};
  Eigen::Vector3d size_min = Eigen::Vector3d(0.1, 0.02, 0.1);  ///< full extents [m]
  Eigen::Vector3d size_max = Eigen::Vector3d(0.4, 0.05, 0.4);
  Interval speed_m_s{0.1, 0.4};
  /// Where the occluder crosses the line of sight, as a fraction of the camera-object distance.
  Interval sight_fraction{0.3, 0.8};
  /// When it crosses, as a fraction of the episode's duration.
  Interval crossing_fraction{0.1, 0.9};
  ColourRange colours{Eigen::Vector3d::Constant(0.1), Eigen::Vector3d::Constant(0.9)};
  BlockSeed seed;

  template <class Self, class V>
  static void Fields(Self& s, V& v) {
    v("count", s.count, Between(0, 50));
    v("size_min", s.size_min, Above(0, "m"));
    v("size_max", s.size_max, Above(0, "m"));
    v("speed_m_s", s.speed_m_s, Between(0, 100, "m/s"));
    v("sight_fraction", s.sight_fraction, Between(0, 1));
    v("crossing_fraction", s.crossing_fraction, Between(0, 1));
    ColourRange::Fields(s.colours, v);
    v("seed", s.seed);
  }
  void Check(FieldChecker& c) const;
};
struct NoiseRandomization {
  Interval sigma{0.0, 0.0};  ///< Gaussian pixel noise [grey levels]
  BlockSeed seed;

  template <class Self, class V>
  static void Fields(Self& s, V& v) {
    v("sigma", s.sigma, Between(0, 128));
    v("seed", s.seed);
  }
};
struct BlurRandomization {
  double probability = 1.0;  ///< of an episode having motion blur (else none)
  IntRange subframes{2, 4};
  Interval exposure_s{0.004, 0.012};  ///< shorter than the camera's frame period (DatasetConfig)
  BlockSeed seed;

  template <class Self, class V>
  static void Fields(Self& s, V& v) {
    v("probability", s.probability, Between(0, 1));
    v("subframes", s.subframes, Between(1, 64));
    v("exposure_s", s.exposure_s, AboveUpTo(0, 1, "s"));
    v("seed", s.seed);
  }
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

  template <class Self, class V>
  static void Fields(Self& s, V& v) {
    v.Section("target", s.target);
    v.Section("camera", s.camera);
    v.Section("light", s.light);
    v.Section("background", s.background);
    v.Section("backdrop", s.backdrop);
    v.Section("occluders", s.occluders);
    v.Section("noise", s.noise);
    v.Section("blur", s.blur);
  }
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

  template <class Self, class V>
  static void Fields(Self& s, V& v) {
    v("tag_max_translation_error_mm", s.tag_max_translation_error_mm, Above(0, "mm"));
    v("tag_max_rotation_error_deg", s.tag_max_rotation_error_deg, Above(0, "deg"));
    v("pose_max_translation_error_mm", s.pose_max_translation_error_mm, Above(0, "mm"));
    v("pose_max_rotation_error_deg", s.pose_max_rotation_error_deg, Above(0, "deg"));
    v("min_visible_fraction", s.min_visible_fraction, AboveUpTo(0, 1));
  }
};

struct DatasetConfig {
  std::filesystem::path file;
  std::string name;  ///< names the output folder: non-empty, no '/'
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

  template <class Self, class V>
  static void Fields(Self& s, V& v) {
    v("name", s.name, NoRule().Required());
    v("base_scenario", s.base_scenario, NoRule().Required());
    v("set", s.fixed_overrides);
    v("seed", s.seed);
    v("episodes", s.episodes, Between(1, 100000).Required());
    v("duration_s", s.duration_s, AboveUpTo(0, 1e4, "s").Seconds());
    v("save_every_k_frames", s.save_every_k_frames, Between(1, 100000));
    v("skip_first_s", s.skip_first_s, AtLeast(0, "s").Seconds());
    v("split", s.split);
    v("first_scene_id", s.first_scene_id, AtLeast(0));
    v("depth_scale", s.depth_scale, AboveUpTo(0, 100, "mm per unit"));
    v("png_compression", s.png_compression, Between(-1, 9).Note("-1 = fast, else a zlib level"));
    v.Section("outcome", s.outcome);
    v.Section("randomize", s.randomize);
  }
  /// The rules across fields and against the base scenario (its camera).
  void Check(FieldChecker& c) const;
  /// Checks a dataset config built or changed in code as the parser checks a file (vfg::Error).
  void Validate() const;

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
