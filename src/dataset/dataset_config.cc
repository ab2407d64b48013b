#include "dataset/dataset_config.h"

#include <fmt/format.h>

#include <cctype>
#include <cmath>

namespace vfg::dataset {
namespace {

// [lo, hi] with lo <= hi, both in [min, max].
Interval GetInterval(const vfg::ConfigNode& node, const char* key, const Interval& fallback,
                     double min, double max) {
  if (!node.Has(key)) return fallback;
  const std::vector<double> v = node.Get<std::vector<double>>(key);
  node.Require(v.size() == 2, key, fmt::format("needs [lo, hi], got {} numbers", v.size()));
  node.Require(v[0] <= v[1], key, "needs lo <= hi");
  node.Require(v[0] >= min && v[1] <= max, key,
               fmt::format("must lie in [{}, {}]", FormatNumber(min), FormatNumber(max)));
  return Interval{v[0], v[1]};
}

// Two whole numbers [lo, hi] with lo <= hi in [min, max].
std::pair<int, int> GetIntRange(const vfg::ConfigNode& node, const char* key,
                                std::pair<int, int> fallback, int min, int max) {
  if (!node.Has(key)) return fallback;
  const std::vector<double> v = node.Get<std::vector<double>>(key);
  node.Require(v.size() == 2 && v[0] == std::floor(v[0]) && v[1] == std::floor(v[1]), key,
               "needs two whole numbers [lo, hi]");
  node.Require(v[0] <= v[1] && v[0] >= min && v[1] <= max, key,
               fmt::format("needs lo <= hi within [{}, {}]", min, max));
  return {static_cast<int>(v[0]), static_cast<int>(v[1])};
}

// Two whole numbers [a, b], each in [min, max] (not a range: a > b is fine).
std::pair<int, int> GetIntPair(const vfg::ConfigNode& node, const char* key,
                               std::pair<int, int> fallback, int min, int max) {
  if (!node.Has(key)) return fallback;
  const std::vector<double> v = node.Get<std::vector<double>>(key);
  node.Require(v.size() == 2 && v[0] == std::floor(v[0]) && v[1] == std::floor(v[1]), key,
               "needs two whole numbers");
  node.Require(v[0] >= min && v[0] <= max && v[1] >= min && v[1] <= max, key,
               fmt::format("both entries must be in [{}, {}]", min, max));
  return {static_cast<int>(v[0]), static_cast<int>(v[1])};
}

Eigen::Vector3d GetColour(const vfg::ConfigNode& node, const char* key,
                          const Eigen::Vector3d& fallback) {
  const Eigen::Vector3d c = node.Get<Eigen::Vector3d>(key, fallback);
  node.Require(c.minCoeff() >= 0.0 && c.maxCoeff() <= 1.0, key, "colour entries must be in [0, 1]");
  return c;
}

void RequireOrdered(const vfg::ConfigNode& node, const char* key, const Eigen::Vector3d& lo,
                    const Eigen::Vector3d& hi) {
  node.Require((hi - lo).minCoeff() >= 0.0, key, "must be >= its minimum in every entry");
}

// `color_min` and `color_max` (each entry in [0, 1], max >= min), over the values given.
void GetColourRange(const vfg::ConfigNode& node, Eigen::Vector3d* lo, Eigen::Vector3d* hi) {
  *lo = GetColour(node, "color_min", *lo);
  *hi = GetColour(node, "color_max", *hi);
  RequireOrdered(node, "color_max", *lo, *hi);
}

double GetProbability(const vfg::ConfigNode& node, double fallback) {
  const double p = node.Get<double>("probability", fallback);
  node.Require(p >= 0.0 && p <= 1.0, "probability", "must be in [0, 1]");
  return p;
}

double GetAngle(const vfg::ConfigNode& node, const char* key) {
  const double a = node.Get<double>(key, 0.0);
  node.Require(a >= 0.0 && a <= 180.0, key, "must be in [0, 180] deg");
  return a;
}

std::uint64_t GetSeed(const vfg::ConfigNode& node, std::uint64_t fallback) {
  return static_cast<std::uint64_t>(
      node.Get<std::int64_t>("seed", static_cast<std::int64_t>(fallback)));
}

PoseRandomization ParsePoseRandomization(const vfg::ConfigNode& n, std::uint64_t dataset_seed) {
  PoseRandomization t;
  t.position_offset_m = n.Get<Eigen::Vector3d>("position_offset_m", t.position_offset_m);
  n.Require(t.position_offset_m.minCoeff() >= 0.0 && t.position_offset_m.maxCoeff() <= 1.0,
            "position_offset_m", "entries must be in [0, 1] m");
  t.rotation_deg = GetAngle(n, "rotation_deg");
  t.seed = GetSeed(n, dataset_seed);
  n.Finish();
  return t;
}

void ParseRandomization(const vfg::ConfigNode& r, const DatasetConfig& c, Randomization* out) {
  const cosim::CameraSetup& camera = *c.base.camera;
  const double frame_period = 1.0 / camera.camera.timing.fps;
  if (auto n = r.MaybeChild("target")) out->target = ParsePoseRandomization(*n, c.seed);
  if (auto n = r.MaybeChild("camera")) out->camera = ParsePoseRandomization(*n, c.seed);
  if (auto n = r.MaybeChild("light")) {
    LightRandomization t;
    t.direction_deg = GetAngle(*n, "direction_deg");
    if (n->Has("intensity")) t.intensity = GetInterval(*n, "intensity", {}, 0.0, 4.0);
    t.seed = GetSeed(*n, c.seed);
    n->Finish();
    out->light = t;
  }
  if (auto n = r.MaybeChild("background")) {
    BackgroundRandomization t;
    GetColourRange(*n, &t.color_min, &t.color_max);
    t.seed = GetSeed(*n, c.seed);
    n->Finish();
    out->background = t;
  }
  if (auto n = r.MaybeChild("backdrop")) {
    r.Require(camera.camera.mount.link.empty(), "backdrop",
              "a backdrop is placed from the camera's pose: it needs a camera fixed in the world");
    BackdropRandomization t;
    t.probability = GetProbability(*n, t.probability);
    t.distance_m = GetInterval(*n, "distance_m", t.distance_m, 0.1, 0.95 * camera.camera.far_m);
    n->Require(t.distance_m.lo > 0.0, "distance_m", "must be > 0 m");
    const auto tiles = GetIntPair(*n, "tiles", {t.tiles_u, t.tiles_v}, 1, 256);
    t.tiles_u = tiles.first;
    t.tiles_v = tiles.second;
    t.colors = n->Get<int>("colors", t.colors);
    n->Require(t.colors >= 1 && t.colors <= 64, "colors", "must be in [1, 64]");
    GetColourRange(*n, &t.color_min, &t.color_max);
    t.margin = n->Get<double>("margin", t.margin);
    n->Require(t.margin >= 1.0 && t.margin <= 10.0, "margin", "must be in [1, 10]");
    t.seed = GetSeed(*n, c.seed);
    n->Finish();
    out->backdrop = t;
  }
  if (auto n = r.MaybeChild("occluders")) {
    r.Require(camera.camera.mount.link.empty(), "occluders",
              "occluders are placed across the camera's line of sight: they need a camera fixed "
              "in the world");
    OccluderRandomization t;
    const auto count = GetIntRange(*n, "count", {t.count_min, t.count_max}, 0, 50);
    t.count_min = count.first;
    t.count_max = count.second;
    t.size_min = n->Get<Eigen::Vector3d>("size_min", t.size_min);
    t.size_max = n->Get<Eigen::Vector3d>("size_max", t.size_max);
    n->Require(t.size_min.minCoeff() > 0.0, "size_min", "extents must be > 0 m");
    RequireOrdered(*n, "size_max", t.size_min, t.size_max);
    t.speed_m_s = GetInterval(*n, "speed_m_s", t.speed_m_s, 0.0, 100.0);
    t.sight_fraction = GetInterval(*n, "sight_fraction", t.sight_fraction, 0.0, 1.0);
    t.crossing_fraction = GetInterval(*n, "crossing_fraction", t.crossing_fraction, 0.0, 1.0);
    GetColourRange(*n, &t.color_min, &t.color_max);
    t.seed = GetSeed(*n, c.seed);
    n->Finish();
    out->occluders = t;
  }
  if (auto n = r.MaybeChild("noise")) {
    NoiseRandomization t;
    t.sigma = GetInterval(*n, "sigma", t.sigma, 0.0, 128.0);
    t.seed = GetSeed(*n, c.seed);
    n->Finish();
    out->noise = t;
  }
  if (auto n = r.MaybeChild("blur")) {
    BlurRandomization t;
    t.probability = GetProbability(*n, t.probability);
    const auto sub = GetIntRange(*n, "subframes", {t.subframes_min, t.subframes_max}, 1, 64);
    t.subframes_min = sub.first;
    t.subframes_max = sub.second;
    t.exposure_s = GetInterval(*n, "exposure_s", t.exposure_s, 0.0, 1.0);
    n->Require(t.exposure_s.lo > 0.0 && t.exposure_s.hi < frame_period, "exposure_s",
               fmt::format("must be > 0 and shorter than the camera's frame period ({} s)",
                           FormatNumber(frame_period)));
    t.seed = GetSeed(*n, c.seed);
    n->Finish();
    out->blur = t;
  }
  r.Finish();
}

}  // namespace

DatasetConfig ParseDatasetConfig(const vfg::ConfigNode& root) {
  DatasetConfig c;
  c.file = root.file();
  c.name = root.Get<std::string>("name");
  root.Require(!c.name.empty() && c.name.find('/') == std::string::npos, "name",
               "must be a non-empty name without '/' (it names the output folder)");
  c.base_scenario_text = root.Get<std::string>("base_scenario");
  c.base_scenario = root.GetExistingFile("base_scenario");
  c.fixed_overrides = root.Get<std::vector<std::string>>("set", {});
  for (const std::string& o : c.fixed_overrides)
    root.Require(o.find('=') != std::string::npos && o.front() != '=', "set",
                 fmt::format("'{}' is not key.path=value", o));
  c.seed = static_cast<std::uint64_t>(root.Get<std::int64_t>("seed", 1));

  c.episodes = root.Get<int>("episodes");
  root.Require(c.episodes >= 1 && c.episodes <= 100000, "episodes", "must be in [1, 100000]");
  c.first_scene_id = root.Get<int>("first_scene_id", c.first_scene_id);
  root.Require(c.first_scene_id >= 0 && c.first_scene_id + c.episodes <= 1000000, "first_scene_id",
               "scene ids (first_scene_id + episode) must be in [0, 999999]");
  if (root.Has("duration_s")) {
    c.duration_s = root.GetSeconds("duration_s");
    root.Require(*c.duration_s > 0.0 && *c.duration_s <= 1e4, "duration_s",
                 "must be in (0, 1e4] s");
  }
  c.save_every_k_frames = root.Get<int>("save_every_k_frames", c.save_every_k_frames);
  root.Require(c.save_every_k_frames >= 1 && c.save_every_k_frames <= 100000, "save_every_k_frames",
               "must be in [1, 100000]");
  c.skip_first_s = root.GetSeconds("skip_first_s", c.skip_first_s, 0.0);
  c.split = root.Get<std::string>("split", c.split);
  bool split_ok = !c.split.empty();
  for (char ch : c.split)
    split_ok = split_ok && (std::islower(static_cast<unsigned char>(ch)) ||
                            std::isdigit(static_cast<unsigned char>(ch)) || ch == '_');
  root.Require(split_ok, "split", "must be lower-case letters, digits and '_' (e.g. train, test)");
  c.depth_scale = root.Get<double>("depth_scale", c.depth_scale);
  root.Require(c.depth_scale > 0.0 && c.depth_scale <= 100.0, "depth_scale",
               "must be in (0, 100] mm per unit");
  c.png_compression = root.Get<int>("png_compression", c.png_compression);
  root.Require(c.png_compression >= -1 && c.png_compression <= 9, "png_compression",
               "must be -1 (fast) or a zlib level in [0, 9]");

  if (auto o = root.MaybeChild("outcome")) {
    OutcomeThresholds& t = c.outcome;
    const auto positive = [&](const char* key, double* value) {
      *value = o->Get<double>(key, *value);
      o->Require(*value > 0.0, key, "must be > 0");
    };
    positive("tag_max_translation_error_mm", &t.tag_max_translation_error_mm);
    positive("tag_max_rotation_error_deg", &t.tag_max_rotation_error_deg);
    positive("pose_max_translation_error_mm", &t.pose_max_translation_error_mm);
    positive("pose_max_rotation_error_deg", &t.pose_max_rotation_error_deg);
    t.min_visible_fraction = o->Get<double>("min_visible_fraction", t.min_visible_fraction);
    o->Require(t.min_visible_fraction > 0.0 && t.min_visible_fraction <= 1.0,
               "min_visible_fraction", "must be in (0, 1]");
    o->Finish();
  }

  // The base scenario as every episode starts from it: it must have a pinhole camera.
  std::vector<vfg::ConfigOverride> fixed;
  for (const std::string& o : c.fixed_overrides) fixed.push_back({o, root.Where("set")});
  c.base = cosim::LoadScenario(c.base_scenario, fixed);
  root.Require(c.base.camera.has_value(), "base_scenario",
               fmt::format("'{}' has no camera: a dataset needs images", c.base_scenario.string()));
  root.Require(c.base.camera->camera.distortion.IsZero(), "base_scenario",
               fmt::format("the camera of '{}' has lens distortion; BOP describes a pinhole camera "
                           "(cam_K) only",
                           c.base_scenario.string()));
  root.Require(c.skip_first_s >= 0.0 && c.skip_first_s < c.EpisodeDuration(), "skip_first_s",
               "must be >= 0 and shorter than an episode");

  if (auto r = root.MaybeChild("randomize")) ParseRandomization(*r, c, &c.randomize);
  root.Finish();
  return c;
}

DatasetConfig LoadDatasetConfig(const std::filesystem::path& file,
                                const std::vector<std::string>& overrides) {
  return ParseDatasetConfig(vfg::ConfigNode::LoadFile(file, overrides));
}

}  // namespace vfg::dataset
