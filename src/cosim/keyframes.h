#pragma once
// Piecewise-linear paths through timed 3-D keyframes (occluder positions, camera look-at
// points). Before the first key and after the last the path holds still.

#include <Eigen/Core>
#include <vector>

#include "core/config_node.h"

namespace vfg::cosim {

struct Keyframe {
  double t_s = 0.0;
  Eigen::Vector3d value = Eigen::Vector3d::Zero();
};

class KeyframePath {
 public:
  KeyframePath() = default;
  explicit KeyframePath(std::vector<Keyframe> keys);

  bool empty() const { return keys_.empty(); }
  const std::vector<Keyframe>& keys() const { return keys_; }
  /// Value at time t [s] (linear between keys, clamped outside).
  Eigen::Vector3d At(double t_s) const;

 private:
  std::vector<Keyframe> keys_;
};

/// Reads a list of {t, <value_key>: [x, y, z]} mappings under `key`; times must increase.
KeyframePath ParseKeyframePath(const vfg::ConfigNode& node, const char* key, const char* value_key);

}  // namespace vfg::cosim
