#pragma once
// Piecewise-linear paths through timed 3-D keyframes (occluder positions, camera look-at
// points). Before the first key and after the last the path holds still.
//
// YAML: a list of `{t, <value key>: [x, y, z]}` (the value key names what the path moves:
// `position` for an occluder, `look_at` for a camera); times must increase.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/field_list.h"

namespace vfg::cosim {

struct Keyframe {
  double t_s = 0.0;
  Eigen::Vector3d value = Eigen::Vector3d::Zero();
};

/// The value keys of the paths a scenario gives.
inline constexpr char kPositionKey[] = "position";
inline constexpr char kLookAtKey[] = "look_at";

/// One keyframe of a file, `{t, <kValue>: [x, y, z]}`.
template <const char* kValue>
struct KeyframeEntry : Keyframe {
  template <class Self, class V>
  static void Fields(Self& s, V& v) {
    v("t", s.t_s, AtLeast(0, "s").Seconds().Required());
    v(kValue, s.value, NoRule().Required());
  }
};

/// A path whose keyframes a file lists under one key (`KeyframePath<kPositionKey>`: the
/// occluders' `path`); a field list reads and echoes it with `v.List(key, path.keys)` and checks
/// it with CheckKeyframes.
template <const char* kValue>
struct KeyframePath {
  std::vector<KeyframeEntry<kValue>> keys;

  bool empty() const { return keys.empty(); }
  /// Value at time t [s] (linear between keys, clamped outside).
  Eigen::Vector3d At(double t_s) const;
};

/// Times increase along the path listed under `key` (each entry named as "key[i].t").
void CheckKeyframeTimes(FieldChecker& c, const char* key, const std::vector<double>& times);

template <const char* kValue>
Eigen::Vector3d KeyframePath<kValue>::At(double t_s) const {
  if (keys.empty()) return Eigen::Vector3d::Zero();
  if (t_s <= keys.front().t_s) return keys.front().value;
  if (t_s >= keys.back().t_s) return keys.back().value;
  for (std::size_t i = 1; i < keys.size(); ++i) {
    if (t_s <= keys[i].t_s) {
      const Keyframe& a = keys[i - 1];
      const Keyframe& b = keys[i];
      const double s = (t_s - a.t_s) / (b.t_s - a.t_s);
      return a.value + s * (b.value - a.value);
    }
  }
  return keys.back().value;
}

/// The path's rules: times increase; at least one keyframe when `required`.
template <const char* kValue>
void CheckKeyframes(FieldChecker& c, const char* key, const KeyframePath<kValue>& path,
                    bool required) {
  c.Require(!required || !path.empty(), key, "needs at least one keyframe");
  std::vector<double> times;
  for (const Keyframe& k : path.keys) times.push_back(k.t_s);
  CheckKeyframeTimes(c, key, times);
}

}  // namespace vfg::cosim
