#include "control/controller_config.h"

#include <gtest/gtest.h>

#include "core/config_node.h"
#include "core/rotation.h"
#include "support/paper_fixture.h"

namespace vfg::control {
namespace {

TEST(ControllerConfig, Table2DefaultsAndProjectedRd) {
  const ControllerConfig c = PaperTable2();
  EXPECT_DOUBLE_EQ(c.f_d, 10.0);
  EXPECT_DOUBLE_EQ(c.K_p, 4.762);
  EXPECT_DOUBLE_EQ(c.K_o, 0.238);
  EXPECT_DOUBLE_EQ(c.damping[0], 0.1003);
  EXPECT_DOUBLE_EQ(c.damping[10], 0.00468);
  EXPECT_DOUBLE_EQ(c.damping[14], 0.00648);
  EXPECT_NEAR((c.R_d.rotation.transpose() * c.R_d.rotation - Eigen::Matrix3d::Identity()).norm(), 0,
              1e-12);
  EXPECT_GT(c.R_d.residual, 1e-3);  // printed to two decimals
  EXPECT_LT(c.R_d.residual, 1e-2);
  // R_d = R_y(-20 deg) R_z(+20 deg) to the printed digits.
  const Eigen::Matrix3d expected = (Eigen::AngleAxisd(Radians(-20), Eigen::Vector3d::UnitY()) *
                                    Eigen::AngleAxisd(Radians(20), Eigen::Vector3d::UnitZ()))
                                       .toRotationMatrix();
  EXPECT_LT(Degrees(RotationDistance(c.R_d.rotation, expected)), 0.3);
}

TEST(ControllerConfig, DeviationScalesApplyToTheirGroupOnly) {
  const ControllerConfig c = ParseControllerConfig(
      ConfigNode::LoadString("finger_damping_scale: 10\narm_damping_scale: 2\n", "c.yaml"), 18);
  const GraspGains g = c.Gains(testing::PaperHand());
  EXPECT_DOUBLE_EQ(g.damping[0], 2 * 0.1003);
  EXPECT_DOUBLE_EQ(g.damping[17], 10 * 0.00099);
  EXPECT_EQ(g.radii, (std::vector<double>{0.07, 0.07, 0.07}));
}

TEST(ControllerConfig, RejectsBadValues) {
  const auto parse = [](const std::string& text) {
    return ParseControllerConfig(ConfigNode::LoadString(text, "c.yaml"), 18);
  };
  EXPECT_THROW(parse("K_p: -1\n"), ConfigError);
  EXPECT_THROW(parse("damping: {arm: [1, 2]}\n"), ConfigError);
  EXPECT_THROW(parse("damping: {pinky: [1, 2, 3, 4]}\n"), ConfigError);
  EXPECT_THROW(parse("R_d: [[1, 0, 0], [0, 1, 0], [0, 0, -1]]\n"), ConfigError);   // reflection
  EXPECT_THROW(parse("R_d: [[1, 0.2, 0], [0, 1, 0], [0, 0, 1]]\n"), ConfigError);  // far off
  EXPECT_THROW(parse("rate_hz: 0\n"), ConfigError);
}

}  // namespace
}  // namespace vfg::control
