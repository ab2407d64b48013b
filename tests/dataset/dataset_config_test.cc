// Dataset files: the shipped one loads with its fields; every kind of bad input is a ConfigError
// naming the file, the line and the key.

#include "dataset/dataset_config.h"

#include <gtest/gtest.h>

#include "dataset_test_support.h"

namespace vfg::dataset {
namespace {

TEST(DatasetConfig, ShippedDatasetLoads) {
  const DatasetConfig c = LoadDatasetConfig(testing::SourceRoot() / "experiments" / "dataset.yaml");
  EXPECT_EQ(c.name, "vfgrasp_prism");
  EXPECT_EQ(c.split, "train");
  EXPECT_GE(c.episodes, 1);
  EXPECT_GE(c.save_every_k_frames, 1);
  ASSERT_TRUE(c.base.has_camera());
  EXPECT_TRUE(c.base.cameras.front().camera.distortion.IsZero());
  // A few thousand frames: episodes x duration x fps / k.
  const double images = c.episodes * c.EpisodeDuration() *
                        c.base.cameras.front().camera.timing.fps / c.save_every_k_frames;
  EXPECT_GE(images, 2000);
  EXPECT_LE(images, 10000);
  const Randomization& r = c.randomize;
  EXPECT_TRUE(r.target && r.camera && r.light && r.background && r.backdrop && r.occluders &&
              r.noise && r.blur);
  // The fixed overrides are applied to the base scenario.
  EXPECT_FALSE(c.base.output.video);
}

class BadDatasetFiles : public ::testing::Test {
 protected:
  void SetUp() override { dir = testing::FreshDir("dataset_config"); }

  // Loads `body` (after name and base_scenario) and returns the ConfigError it must raise.
  ConfigError Expect(const std::string& body) {
    const auto file = testing::WriteDatasetFile(dir, "bad", body);
    try {
      LoadDatasetConfig(file);
    } catch (const ConfigError& e) {
      return e;
    }
    ADD_FAILURE() << "no ConfigError for:\n" << body;
    return ConfigError("", 0, "", "");
  }
  // The error names this file, `key` and a line > 0.
  void ExpectKey(const std::string& body, const std::string& key) {
    const ConfigError e = Expect(body);
    EXPECT_EQ(e.key(), key) << e.what();
    EXPECT_EQ(e.file(), (dir / "bad.yaml").string()) << e.what();
    EXPECT_GT(e.line(), 0) << e.what();
  }
  std::filesystem::path dir;
};

TEST_F(BadDatasetFiles, UnknownKeysAreRejected) {
  ExpectKey("episodes: 1\nepisode_count: 3\n", "episode_count");
  ExpectKey("episodes: 1\nrandomize:\n  target: {rotation_deg: 3, rotate_deg: 4}\n",
            "randomize.target.rotate_deg");
  ExpectKey("episodes: 1\nrandomize:\n  lighting: {direction_deg: 3}\n", "randomize.lighting");
  ExpectKey("episodes: 1\noutcome: {min_visible: 0.5}\n", "outcome.min_visible");
}

TEST_F(BadDatasetFiles, WrongTypesAndImpossibleValuesAreRejected) {
  ExpectKey("episodes: many\n", "episodes");
  ExpectKey("episodes: 0\n", "episodes");
  ExpectKey("episodes: 2\nsave_every_k_frames: 0\n", "save_every_k_frames");
  ExpectKey("episodes: 2\nduration_s: -1\n", "duration_s");
  ExpectKey("episodes: 2\nduration_s: 2\nskip_first_s: 3\n", "skip_first_s");
  ExpectKey("episodes: 2\nsplit: Train/a\n", "split");
  ExpectKey("episodes: 2\ndepth_scale: 0\n", "depth_scale");
  ExpectKey("episodes: 2\npng_compression: 12\n", "png_compression");
  ExpectKey("episodes: 2\nfirst_scene_id: 999999\n", "first_scene_id");
  ExpectKey("episodes: 2\nset: [duration_s]\n", "set");
  ExpectKey("episodes: 1\nrandomize:\n  noise: {sigma: [5, 1]}\n", "randomize.noise.sigma");
  ExpectKey("episodes: 1\nrandomize:\n  noise: {sigma: [0, 500]}\n", "randomize.noise.sigma");
  ExpectKey("episodes: 1\nrandomize:\n  target: {rotation_deg: 270}\n",
            "randomize.target.rotation_deg");
  ExpectKey("episodes: 1\nrandomize:\n  light: {intensity: [1]}\n", "randomize.light.intensity");
  ExpectKey(
      "episodes: 1\nrandomize:\n  background: {color_min: [0.5, 0.5, 0.5], "
      "color_max: [0.4, 0.9, 0.9]}\n",
      "randomize.background.color_max");
  ExpectKey("episodes: 1\nrandomize:\n  occluders: {count: [2, 1]}\n", "randomize.occluders.count");
  ExpectKey("episodes: 1\nrandomize:\n  occluders: {count: [0, 1.5]}\n",
            "randomize.occluders.count");
  ExpectKey("episodes: 1\nrandomize:\n  backdrop: {probability: 1.5}\n",
            "randomize.backdrop.probability");
  // An exposure of one frame period or more (30 fps: 33.3 ms) cannot be.
  ExpectKey("episodes: 1\nrandomize:\n  blur: {exposure_s: [0.01, 0.04]}\n",
            "randomize.blur.exposure_s");
}

TEST_F(BadDatasetFiles, TheBaseScenarioMustExistAndHaveAPinholeCamera) {
  // Missing base scenario: named with its key.
  const auto missing = testing::WriteFile(dir / "missing.yaml",
                                          "name: x\nbase_scenario: nowhere.yaml\nepisodes: 1\n");
  try {
    LoadDatasetConfig(missing);
    ADD_FAILURE() << "no error for a missing base scenario";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "base_scenario");
  }
  // A scenario without a camera.
  const auto no_camera = testing::WriteFile(
      dir / "no_camera.yaml",
      fmt::format("name: x\nbase_scenario: {}\nepisodes: 1\n",
                  (testing::SourceRoot() / "experiments" / "paper_table2.yaml").string()));
  try {
    LoadDatasetConfig(no_camera);
    ADD_FAILURE() << "no error for a base scenario without a camera";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "base_scenario") << e.what();
  }
  // A camera with lens distortion: BOP has no distortion model.
  std::string camera = testing::ReadFile(testing::Asset("cameras/default.yaml"));
  camera.replace(camera.find("k1: 0.0"), 7, "k1: -0.2");
  const auto camera_file = testing::WriteFile(dir / "distorted.yaml", camera);
  const ConfigError e =
      Expect(fmt::format("episodes: 1\nset: [\"camera.model={}\"]\n", camera_file.string()));
  EXPECT_EQ(e.key(), "base_scenario") << e.what();
  EXPECT_NE(std::string(e.what()).find("distortion"), std::string::npos) << e.what();
  // A fixed override that makes the scenario invalid: the scenario's own error.
  const ConfigError bad_set = Expect("episodes: 1\nset: [\"controller.K_p=-1\"]\n");
  EXPECT_EQ(bad_set.key(), "controller.K_p") << bad_set.what();
}

// Expects Validate() to throw a vfg::Error whose message holds `needle`.
void ExpectInvalid(const DatasetConfig& c, const std::string& needle) {
  try {
    c.Validate();
    ADD_FAILURE() << "no error; expected one naming " << needle;
  } catch (const vfg::Error& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(DatasetConfig, ConfigsChangedInCodeAreValidatedAsFilesAre) {
  const DatasetConfig shipped =
      LoadDatasetConfig(testing::SourceRoot() / "experiments" / "dataset.yaml");
  EXPECT_NO_THROW(shipped.Validate());
  DatasetConfig c = shipped;
  c.episodes = 0;
  ExpectInvalid(c, "episodes = 0");
  c = shipped;
  c.randomize.occluders->count = {3, 1};
  ExpectInvalid(c, "randomize.occluders.count = [3, 1]: needs lo <= hi");
  c = shipped;
  c.randomize.blur->exposure_s.hi = 0.05;
  ExpectInvalid(c, "randomize.blur.exposure_s");
  c = shipped;
  c.randomize.background->colours.color_min.x() = 1.0;
  c.randomize.background->colours.color_max.x() = 0.5;
  ExpectInvalid(c, "randomize.background.color_max");
  c = shipped;
  c.base.physics.dt_s = -1.0;  // the base scenario is checked too
  ExpectInvalid(c, "dt");
}

TEST(DatasetConfig, OverridesChangeTheFilesFields) {
  const DatasetConfig c = LoadDatasetConfig(testing::SourceRoot() / "experiments" / "dataset.yaml",
                                            {"episodes=3", "duration_s=1.5"});
  EXPECT_EQ(c.episodes, 3);
  EXPECT_DOUBLE_EQ(c.EpisodeDuration(), 1.5);
}

}  // namespace
}  // namespace vfg::dataset
