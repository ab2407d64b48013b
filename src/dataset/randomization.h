#pragma once
// The randomisation of one episode as scenario overrides ("key.path=value", what `vfgrasp run
// --set` takes), so that the base scenario plus these overrides describe the episode completely
// and `vfgrasp run BASE --set ...` replays it.
//
// Determinism: each randomisation block draws from its own std::mt19937_64, seeded through
// std::seed_seq (both fully specified by the C++ standard) from the block's seed, the episode
// index and the block, and turned into doubles by the generator's top 53 bits. An episode's
// draws therefore depend only on the dataset's seeds and the episode index: never on the
// number of workers, the order episodes run in, or the other blocks.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "dataset/dataset_config.h"

namespace vfg::dataset {

/// One episode of a dataset.
struct EpisodePlan {
  int episode = 0;         ///< index in [0, episodes)
  int scene_id = 0;        ///< first_scene_id + episode
  std::uint64_t seed = 0;  ///< the episode's scenario seed and image-noise seed
  /// The dataset's fixed overrides, then the drawn ones, in a fixed order.
  std::vector<std::string> overrides;
};

/// The plan of episode `episode` (0 <= episode < config.episodes).
EpisodePlan PlanEpisode(const DatasetConfig& config, int episode);

/// A deterministic generator for one block of one episode.
class BlockRandom {
 public:
  BlockRandom(std::uint64_t seed, int episode, int block);
  /// Uniform in [0, 1) from the top 53 bits of one draw.
  double Unit();
  /// Uniform in [lo, hi].
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Unit(); }
  double Uniform(const Interval& i) { return Uniform(i.lo, i.hi); }
  /// Uniform whole number in [lo, hi].
  int Integer(int lo, int hi);
  /// True with probability p.
  bool Chance(double p) { return Unit() < p; }
  /// Uniform on the unit sphere.
  Eigen::Vector3d Direction();
  /// Uniform per axis in [-a_i, a_i].
  Eigen::Vector3d Offset(const Eigen::Vector3d& a);
  /// A rotation about a uniform axis by an angle uniform in [0, max_deg].
  Eigen::Matrix3d SmallRotation(double max_deg);
  /// The raw 64-bit draw.
  std::uint64_t Bits() { return rng_(); }

 private:
  std::mt19937_64 rng_;
};

/// Numbers as YAML flow text that reads back to the same double (shortest round trip).
std::string YamlNumber(double v);
std::string YamlVector(const Eigen::Vector3d& v);
/// Rows of a 3x3 matrix, as scenario files write rotations.
std::string YamlMatrix(const Eigen::Matrix3d& m);

}  // namespace vfg::dataset
