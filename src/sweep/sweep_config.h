#pragma once
// A sweep: one base scenario and the conditions to vary, as blocks of a grid crossed with seeded
// random samples. Each episode is the base scenario plus overrides ("key.path=value", as
// `vfgrasp run --set` takes them), so it is described completely by its parameters.
//
// Parameters are scenario fields (any "a.b.c" path, e.g. controller.variant,
// camera.realism.noise_sigma, camera.timing.latency_s, seed) or these derived ones:
//   outage.onset_s, outage.duration_s, outage.travel_s   a plate slides into the line of sight,
//       stays for duration_s, slides out (geometry from the sweep's `outage:` template)
//   frameout.onset_s, frameout.duration_s, frameout.turn_s   the camera turns away from the
//       object and back (look-at points from the `frameout:` template)
//   blur.exposure_s   exposure time with 4 sub-frames of motion blur (0: no blur)

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "core/config_node.h"
#include "core/field_list.h"

namespace vfg::sweep {

/// How one random parameter is drawn.
struct RandomParameter {
  std::string name;
  enum class Kind { kUniform, kLogUniform, kChoice } kind = Kind::kUniform;
  double low = 0.0, high = 1.0;      ///< uniform / log-uniform bounds
  std::vector<std::string> choices;  ///< YAML values, for kChoice
};

/// A grid (every combination of its values) crossed with `samples` random draws.
struct SweepBlock {
  std::string name;
  std::vector<std::pair<std::string, std::vector<std::string>>> grid;  ///< in file order
  int samples = 1;  ///< random draws (1 with no random parameters)
  std::uint64_t seed = 1;
  std::vector<RandomParameter> random;
};

/// Geometry of the derived outage and frame-out parameters.
struct OutageTemplate {
  Eigen::Vector3d size = Eigen::Vector3d(0.8, 0.02, 0.8);           ///< plate extents [m]
  Eigen::Vector3d out_before = Eigen::Vector3d(-1.05, 0.06, 0.41);  ///< outside the view, start
  Eigen::Vector3d covering = Eigen::Vector3d(0.31, 0.06, 0.41);     ///< on the line of sight
  Eigen::Vector3d out_after = Eigen::Vector3d(1.55, 0.06, 0.41);    ///< outside the view, end
  double onset_s = 3.0, duration_s = 2.0, travel_s = 0.3;           ///< defaults of the parameters

  template <class Self, class V>
  static void Fields(Self& s, V& v) {
    v("size", s.size, Above(0, "m"));
    v("out_before", s.out_before);
    v("covering", s.covering);
    v("out_after", s.out_after);
    v("onset_s", s.onset_s, AtLeast(0, "s").Seconds());
    v("duration_s", s.duration_s, AtLeast(0, "s").Seconds());
    v("travel_s", s.travel_s, Above(0, "s").Seconds());
  }
};
struct FrameoutTemplate {
  Eigen::Vector3d look_at = Eigen::Vector3d(0.13, 0.50, 0.69);  ///< the object
  Eigen::Vector3d away = Eigen::Vector3d(0.93, 0.50, 0.69);     ///< the object out of view
  double onset_s = 4.0, duration_s = 2.0, turn_s = 0.5;

  template <class Self, class V>
  static void Fields(Self& s, V& v) {
    v("look_at", s.look_at);
    v("away", s.away);
    v("onset_s", s.onset_s, AtLeast(0, "s").Seconds());
    v("duration_s", s.duration_s, AtLeast(0, "s").Seconds());
    v("turn_s", s.turn_s, Above(0, "s").Seconds());
  }
};

/// --smoke: how many episodes (spread over the list) and how long each runs.
struct SmokeOptions {
  int episodes = 4;
  double duration_s = 3.0;

  template <class Self, class V>
  static void Fields(Self& s, V& v) {
    v("episodes", s.episodes, AtLeast(1));
    v("duration_s", s.duration_s, Above(0, "s").Seconds());
  }
};

/// Most episodes a sweep may have (checked before the list is built): the check takes about a
/// millisecond per distinct episode and the list lives in memory; split larger studies into
/// several sweep files (or shards of one).
inline constexpr long kMaxSweepEpisodes = 100000;

struct SweepConfig {
  std::filesystem::path file;
  std::string name;
  std::filesystem::path base_scenario;
  /// The base scenario as parsed YAML in flow style (comments and layout dropped): what the
  /// episode ids hash, with the overrides, so they name what an episode is, not where it was read.
  std::string base_content;
  /// Spellings of the base's path (as given, absolute, normalised, relative to the current
  /// folder) that the ids of vfgrasp before content ids hashed: folders written then resume.
  std::vector<std::string> legacy_bases;
  /// Overrides applied to every episode (e.g. duration_s), before the parameters.
  std::vector<std::pair<std::string, std::string>> fixed;
  OutageTemplate outage;
  FrameoutTemplate frameout;
  std::vector<SweepBlock> blocks;
  SmokeOptions smoke;
};

/// One episode of the sweep.
struct EpisodeSpec {
  int index = 0;  ///< position in the full, deterministic list
  std::string block;
  std::vector<std::pair<std::string, std::string>> parameters;  ///< name -> YAML value
  std::vector<std::string> overrides;  ///< "key.path=value" for `vfgrasp run --set`
  /// 16 hex digits of a hash of the base scenario's content and the overrides (ContentId).
  std::string id;
  /// The ids the same episode had when ids hashed the base's path (one per legacy_bases spelling).
  std::vector<std::string> legacy_ids;
};

/// Version of the episode id scheme, written into each episode's params.json ("id_scheme");
/// params.json without it holds a path-based id of an earlier vfgrasp.
inline constexpr int kEpisodeIdScheme = 2;

/// Loads and validates a sweep file (ConfigError naming file, line and key): the episode count
/// (at most kMaxSweepEpisodes, counted before any episode is built), then every distinct set of
/// overrides once as a scenario.
SweepConfig LoadSweepConfig(const std::filesystem::path& file);

/// Episodes the blocks describe (grid cells x samples, summed; saturates at 1e300), without
/// building them.
double CountEpisodes(const SweepConfig& config);

/// Every episode, in a fixed order (blocks in file order; within a block the random samples
/// outermost, then the grid in file order, last axis fastest).
std::vector<EpisodeSpec> EnumerateEpisodes(const SweepConfig& config);

/// The episodes --smoke runs: `smoke.episodes` of them spread evenly over the list, each with
/// duration_s = smoke.duration_s.
std::vector<EpisodeSpec> SmokeEpisodes(const SweepConfig& config);

/// Names of all parameters (derived ones included), in the order of first appearance.
std::vector<std::string> ParameterNames(const std::vector<EpisodeSpec>& episodes);

}  // namespace vfg::sweep
