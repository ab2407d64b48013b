// The randomisation: every episode's overrides make a valid scenario with values inside the
// configured ranges; draws depend only on the seeds and the episode index, and each block's
// draws do not change when another block is removed.

#include "dataset/randomization.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/rotation.h"
#include "dataset_test_support.h"

namespace vfg::dataset {
namespace {

class Randomisation : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = testing::FreshDir("randomization");
    config =
        LoadDatasetConfig(testing::WriteDatasetFile(
                              dir, "r", testing::SmallRandomisedBody(2.0) + "first_scene_id: 40\n"),
                          {"episodes=60"});
  }
  // The scenario of episode e.
  cosim::Scenario Scenario(int e) const {
    return cosim::LoadScenario(config.base_scenario, PlanEpisode(config, e).overrides);
  }
  std::filesystem::path dir;
  DatasetConfig config;
};

TEST_F(Randomisation, EveryEpisodeIsAValidScenarioInsideTheRanges) {
  const cosim::Scenario& base = config.base;
  const Randomization& r = config.randomize;
  Eigen::Vector3d lowest = Eigen::Vector3d::Constant(1.0), highest = -lowest;
  int blurred = 0;
  for (int e = 0; e < config.episodes; ++e) {
    const EpisodePlan plan = PlanEpisode(config, e);
    EXPECT_EQ(plan.scene_id, 40 + e);
    const cosim::Scenario s = Scenario(e);
    EXPECT_DOUBLE_EQ(s.duration_s, 2.0);
    EXPECT_EQ(s.seed, plan.seed);
    // Target.
    const Eigen::Vector3d dx = s.controller.x_d - base.controller.x_d;
    EXPECT_LE((dx.cwiseAbs() - r.target->position_offset_m).maxCoeff(), 1e-12);
    lowest = lowest.cwiseMin(dx);
    highest = highest.cwiseMax(dx);
    EXPECT_LE(Degrees(RotationDistance(s.controller.R_d, base.controller.R_d)),
              r.target->rotation_deg + 1e-9);
    // Camera.
    const Eigen::Isometry3d& X0 = base.cameras.front().camera.mount.pose;
    const Eigen::Isometry3d& X = s.cameras.front().camera.mount.pose;
    EXPECT_LE(
        ((X.translation() - X0.translation()).cwiseAbs() - r.camera->position_offset_m).maxCoeff(),
        1e-12);
    EXPECT_LE(Degrees(RotationDistance(X.linear(), X0.linear())), r.camera->rotation_deg + 1e-9);
    // Light and background.
    const double turn = std::acos(
        std::clamp(s.look.light_direction.normalized().dot(base.look.light_direction.normalized()),
                   -1.0, 1.0));
    EXPECT_LE(Degrees(turn), r.light->direction_deg + 1e-6);
    EXPECT_GE(s.look.light_intensity, 0.7f - 1e-6f);
    EXPECT_LE(s.look.light_intensity, 1.3f + 1e-6f);
    EXPECT_GE(s.look.background_rgb.minCoeff(), 0.2f - 1e-6f);
    EXPECT_LE(s.look.background_rgb.maxCoeff(), 0.8f + 1e-6f);
    // Backdrop: across the camera's view at the drawn distance, facing the camera.
    ASSERT_TRUE(s.look.backdrop.has_value());
    const Eigen::Vector3d to_wall = s.look.backdrop->center_m - X.translation();
    const double distance = to_wall.dot(X.linear().col(2));
    EXPECT_GE(distance, 2.5 - 1e-9);
    EXPECT_LE(distance, 3.5 + 1e-9);
    EXPECT_NEAR(s.look.backdrop->normal.dot(-X.linear().col(2)), 1.0, 1e-9);
    // One occluder crossing the line of sight within the episode.
    ASSERT_EQ(s.occluders.size(), 1u);
    EXPECT_LE(s.occluders[0].size_m.maxCoeff() / 2, 0.05 + 1e-12);  // half extents
    // Noise and blur.
    const cam::CameraConfig& c = s.cameras.front().camera;
    EXPECT_GE(c.realism.noise_sigma, 1.0);
    EXPECT_LE(c.realism.noise_sigma, 3.0);
    if (c.realism.blur_subframes > 1) {
      ++blurred;
      EXPECT_LE(c.realism.blur_subframes, 3);
      EXPECT_GE(c.timing.exposure_us, 4000);
      EXPECT_LE(c.timing.exposure_us, 8000);
    } else {
      EXPECT_EQ(c.timing.exposure_us, 0);
    }
  }
  // The offsets fill their range (60 draws of U(-a, a): each extreme within 0.2 a).
  EXPECT_LT((lowest + 0.8 * r.target->position_offset_m).maxCoeff(), 0.0);
  EXPECT_GT((highest - 0.8 * r.target->position_offset_m).minCoeff(), 0.0);
  // Blur with probability 1/2: between 15 and 45 of 60 (a 4-sigma band).
  EXPECT_GT(blurred, 15);
  EXPECT_LT(blurred, 45);
}

TEST_F(Randomisation, DrawsDependOnlyOnTheSeedsAndTheEpisode) {
  // Same config, same plan; another dataset seed, another plan.
  EXPECT_EQ(PlanEpisode(config, 7).overrides, PlanEpisode(config, 7).overrides);
  EXPECT_NE(PlanEpisode(config, 7).overrides, PlanEpisode(config, 8).overrides);
  DatasetConfig other = config;
  other.seed = config.seed + 1;
  other.randomize.target->seed = config.randomize.target->seed.value_or(config.seed) + 1;
  EXPECT_NE(PlanEpisode(other, 7).overrides, PlanEpisode(config, 7).overrides);
  // Dropping the noise block leaves the target's draws alone.
  DatasetConfig without_noise = config;
  without_noise.randomize.noise.reset();
  const auto find = [](const EpisodePlan& p, const std::string& prefix) {
    for (const std::string& o : p.overrides)
      if (o.rfind(prefix, 0) == 0) return o;
    return std::string();
  };
  for (int e = 0; e < 5; ++e) {
    const EpisodePlan a = PlanEpisode(config, e), b = PlanEpisode(without_noise, e);
    EXPECT_EQ(find(a, "controller.R_d="), find(b, "controller.R_d="));
    EXPECT_EQ(find(a, "occluders="), find(b, "occluders="));
    EXPECT_FALSE(find(a, "camera.realism.noise_sigma=").empty());
    EXPECT_TRUE(find(b, "camera.realism.noise_sigma=").empty());
  }
}

TEST(BlockRandom, UniformNumbersAndRotations) {
  BlockRandom r(5, 3, 1);
  double lo = 1.0, hi = 0.0, sum = 0.0;
  for (int i = 0; i < 4000; ++i) {
    const double u = r.Unit();
    lo = std::min(lo, u);
    hi = std::max(hi, u);
    sum += u;
  }
  EXPECT_GE(lo, 0.0);
  EXPECT_LT(hi, 1.0);
  EXPECT_NEAR(sum / 4000, 0.5, 0.02);  // sigma of the mean 0.0046
  for (int i = 0; i < 200; ++i) {
    const int k = r.Integer(2, 4);
    EXPECT_GE(k, 2);
    EXPECT_LE(k, 4);
    const Eigen::Matrix3d R = r.SmallRotation(7.0);
    EXPECT_NEAR((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
    EXPECT_LE(Degrees(RotationDistance(R, Eigen::Matrix3d::Identity())), 7.0 + 1e-9);
    EXPECT_NEAR(r.Direction().norm(), 1.0, 1e-12);
  }
  // Overrides read back to the same doubles.
  EXPECT_EQ(std::stod(YamlNumber(0.1 + 0.2)), 0.1 + 0.2);
}

TEST_F(Randomisation, AFillLightIntensityIsDrawnAfterTheKeyLightsDraws) {
  const DatasetConfig with_fill = LoadDatasetConfig(
      dir / "r.yaml", {"episodes=20", "randomize.light.fill_intensity=[0.2, 0.6]"});
  for (int e = 0; e < 20; ++e) {
    const std::vector<std::string> before = PlanEpisode(config, e).overrides;
    const std::vector<std::string> after = PlanEpisode(with_fill, e).overrides;
    for (const std::string& o : before)
      EXPECT_NE(std::find(after.begin(), after.end(), o), after.end()) << o << " changed";
    EXPECT_EQ(after.size(), before.size() + 1);
    const cosim::Scenario s = cosim::LoadScenario(with_fill.base_scenario, after);
    EXPECT_GE(s.look.fill_light_intensity, 0.2f - 1e-6f);
    EXPECT_LE(s.look.fill_light_intensity, 0.6f + 1e-6f);
  }
}

}  // namespace
}  // namespace vfg::dataset
