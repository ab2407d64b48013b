#include "sweep/sweep_config.h"

#include <gtest/gtest.h>

#include "sweep_test_support.h"

namespace vfg::sweep {
namespace {

TEST(SweepConfig, GridTimesRandomSamplesInAFixedOrder) {
  const auto dir = testing::FreshDir("sweep_config");
  const auto file = testing::WriteSweep(dir, R"(
  - name: outage
    grid:
      controller.variant: [paper, oracle]
      outage.duration_s: [1, 2, 4]
    random: {samples: 2, seed: 3, parameters: {outage.onset_s: {uniform: [2.0, 3.0]}}}
  - name: noise
    grid: {camera.realism.noise_sigma: [0, 5]}
)");
  const SweepConfig c = LoadSweepConfig(file);
  const std::vector<EpisodeSpec> e = EnumerateEpisodes(c);
  ASSERT_EQ(e.size(), 2u * 3u * 2u + 2u);
  EXPECT_EQ(e[0].parameters[0],
            (std::pair<std::string, std::string>{"controller.variant", "paper"}));
  EXPECT_EQ(e[1].parameters[1].second, "2");  // the last axis runs fastest
  EXPECT_EQ(e[3].parameters[0].second, "oracle");
  // The same random onset for every grid cell of a sample: paired comparisons.
  EXPECT_EQ(e[0].parameters[2].second, e[5].parameters[2].second);
  EXPECT_NE(e[0].parameters[2].second, e[6].parameters[2].second);
  const double onset = std::stod(e[0].parameters[2].second);
  EXPECT_GE(onset, 2.0);
  EXPECT_LT(onset, 3.0);
  // The derived outage parameters became one occluder override; ids differ per episode.
  bool has_plate = false;
  for (const std::string& o : e[0].overrides)
    has_plate = has_plate || o.rfind("occluders=[{name: plate", 0) == 0;
  EXPECT_TRUE(has_plate);
  EXPECT_NE(e[0].id, e[1].id);
  EXPECT_EQ(EnumerateEpisodes(c)[7].id, e[7].id);  // deterministic
  EXPECT_EQ(e.back().block, "noise");
  EXPECT_EQ(ParameterNames(e),
            (std::vector<std::string>{"controller.variant", "outage.duration_s", "outage.onset_s",
                                      "camera.realism.noise_sigma"}));
  const std::vector<EpisodeSpec> smoke = SmokeEpisodes(c);
  ASSERT_EQ(smoke.size(), 2u);
  EXPECT_EQ(smoke[0].overrides.back(), "duration_s=0.5");
}

TEST(SweepConfig, BadSweepFilesAreRejectedWithFileLineAndKey) {
  const auto dir = testing::FreshDir("sweep_bad");
  const auto expect_error = [&](const std::string& blocks, const std::string& key_part) {
    try {
      LoadSweepConfig(testing::WriteSweep(dir, blocks));
      ADD_FAILURE() << "accepted: " << blocks;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(key_part), std::string::npos) << e.what();
    }
  };
  expect_error("  - {name: a, grid: {outage.lenght_s: [1]}}\n", "outage.lenght_s");
  expect_error("  - {name: a, grid: {controller.variant: []}}\n", "controller.variant");
  expect_error("  - {name: a, grid: {controller.variant: [magic]}}\n", "not a valid scenario");
  expect_error("  - {name: a, grid: {controler.variant: [paper]}}\n", "not a valid scenario");
  expect_error("  - {name: a, gird: {controller.variant: [paper]}}\n", "gird");
  expect_error("  - {name: a, random: {samples: 2, parameters: {seed: {uniform: [3, 1]}}}}\n",
               "uniform");
  expect_error(
      "  - {name: a, grid: {seed: [1]}, random: {samples: 1, parameters: {seed: {choice: [2]}}}}\n",
      "both on the grid and random");
}

}  // namespace
}  // namespace vfg::sweep
