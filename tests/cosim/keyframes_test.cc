#include "cosim/keyframes.h"

#include <gtest/gtest.h>

namespace vfg::cosim {
namespace {

TEST(KeyframePath, InterpolatesLinearlyAndHoldsOutside) {
  const KeyframePath p({{1.0, Eigen::Vector3d(0, 0, 0)}, {3.0, Eigen::Vector3d(2, -2, 4)}});
  EXPECT_EQ(p.At(0.0), Eigen::Vector3d(0, 0, 0));
  EXPECT_EQ(p.At(2.0), Eigen::Vector3d(1, -1, 2));
  EXPECT_EQ(p.At(9.0), Eigen::Vector3d(2, -2, 4));
}

TEST(KeyframePath, RejectsNonIncreasingTimes) {
  const ConfigNode n = ConfigNode::LoadString(
      "path: [{t: 1, position: [0, 0, 0]}, {t: 1, position: [1, 0, 0]}]\n", "k.yaml");
  EXPECT_THROW(ParseKeyframePath(n, "path", "position"), ConfigError);
  const ConfigNode bad = ConfigNode::LoadString("path: [{t: 1, positon: [0, 0, 0]}]\n", "k.yaml");
  EXPECT_THROW(ParseKeyframePath(bad, "path", "position"), ConfigError);
}

}  // namespace
}  // namespace vfg::cosim
