#include "cosim/keyframes.h"

#include <fmt/format.h>

namespace vfg::cosim {

KeyframePath::KeyframePath(std::vector<Keyframe> keys) : keys_(std::move(keys)) {}

Eigen::Vector3d KeyframePath::At(double t_s) const {
  if (keys_.empty()) return Eigen::Vector3d::Zero();
  if (t_s <= keys_.front().t_s) return keys_.front().value;
  if (t_s >= keys_.back().t_s) return keys_.back().value;
  for (std::size_t i = 1; i < keys_.size(); ++i) {
    if (t_s <= keys_[i].t_s) {
      const Keyframe& a = keys_[i - 1];
      const Keyframe& b = keys_[i];
      const double s = (t_s - a.t_s) / (b.t_s - a.t_s);
      return a.value + s * (b.value - a.value);
    }
  }
  return keys_.back().value;
}

KeyframePath ParseKeyframePath(const vfg::ConfigNode& node, const char* key,
                               const char* value_key) {
  std::vector<Keyframe> keys;
  for (const vfg::ConfigNode& k : node.Children(key)) {
    Keyframe f;
    f.t_s = k.GetSeconds("t");
    f.value = k.Get<Eigen::Vector3d>(value_key);
    k.Require(f.t_s >= 0.0, "t", "must be >= 0 s");
    k.Require(keys.empty() || f.t_s > keys.back().t_s, "t",
              fmt::format("keyframe times must increase (previous t = {})",
                          keys.empty() ? 0.0 : keys.back().t_s));
    k.Finish();
    keys.push_back(f);
  }
  node.Require(!keys.empty(), key, "needs at least one keyframe");
  return KeyframePath(std::move(keys));
}

}  // namespace vfg::cosim
