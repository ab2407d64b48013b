#include "sweep/sweep_config.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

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

// Part of issue 24 (ids from content; counting and checking before expanding).

// fig4.yaml with its asset paths made absolute (it can live anywhere), `extra` appended.
std::string Fig4Anywhere(const std::string& extra = "") {
  std::string text = testing::ReadFile(testing::SourceRoot() / "experiments" / "fig4.yaml");
  const std::string from = "../assets/", to = (testing::SourceRoot() / "assets").string() + "/";
  for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at))
    text.replace(at, from.size(), to);
  return text + extra;
}

std::vector<std::string> Ids(const std::filesystem::path& sweep) {
  std::vector<std::string> ids;
  for (const EpisodeSpec& e : EnumerateEpisodes(LoadSweepConfig(sweep))) ids.push_back(e.id);
  return ids;
}

TEST(SweepConfig, IdsNameTheBaseContentAndTheOverridesNotThePaths) {
  const auto dir = testing::FreshDir("sweep_ids");
  const std::string blocks = "  - {name: a, grid: {seed: [1, 2], controller.variant: [paper]}}\n";
  const auto sweep_on = [&](const std::string& sub, const std::string& scenario) {
    std::filesystem::create_directories(dir / sub);
    testing::WriteFile(dir / sub / "base.yaml", scenario);
    return testing::WriteFile(dir / sub / "sweep.yaml",
                              "name: s\nbase: base.yaml\nblocks:\n" + blocks);
  };
  const auto a = sweep_on("a", Fig4Anywhere());
  const std::vector<std::string> ids = Ids(a);
  ASSERT_EQ(ids.size(), 2u);
  EXPECT_NE(ids[0], ids[1]);
  // The same files in another folder, named relative to the current folder or with "..".
  EXPECT_EQ(Ids(sweep_on("moved/deeper", Fig4Anywhere())), ids);
  EXPECT_EQ(Ids(std::filesystem::relative(a)), ids);
  EXPECT_EQ(Ids(dir / "moved" / ".." / "a" / "sweep.yaml"), ids);
  // Comments and layout are not content; a changed value is.
  EXPECT_EQ(Ids(sweep_on("commented", Fig4Anywhere("# a comment\n\n"))), ids);
  const std::vector<std::string> other = Ids(sweep_on("changed", Fig4Anywhere("scene: {}\n")));
  EXPECT_NE(other[0], ids[0]);
  // The ids of before (the base's path as spelled) are kept for reading old folders.
  const SweepConfig c = LoadSweepConfig(a);
  const std::vector<EpisodeSpec> e = EnumerateEpisodes(c);
  EXPECT_NE(
      std::find(c.legacy_bases.begin(), c.legacy_bases.end(), (dir / "a" / "base.yaml").string()),
      c.legacy_bases.end());
  EXPECT_EQ(e[0].legacy_ids.size(), c.legacy_bases.size());
  EXPECT_NE(e[0].legacy_ids[0], e[0].id);
}

TEST(SweepConfig, HugeSweepsAreRefusedByTheirCountBeforeAnyEpisodeIsBuilt) {
  const auto dir = testing::FreshDir("sweep_huge");
  std::string values;
  for (int i = 0; i < 1000; ++i) values += (i ? ", " : "") + std::to_string(i);
  const auto refused = [&](const std::string& blocks, const std::string& count) {
    try {
      LoadSweepConfig(testing::WriteSweep(dir, blocks));
      ADD_FAILURE() << "accepted " << count;
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.key(), "blocks") << e.what();
      EXPECT_NE(e.reason().find("the sweep has " + count + " episodes"), std::string::npos)
          << e.what();
      EXPECT_NE(e.reason().find(std::to_string(kMaxSweepEpisodes)), std::string::npos);
    }
  };
  refused("  - {name: a, grid: {seed: [" + values + "], camera.realism.noise_sigma: [" + values +
              "], camera.timing.latency_s: [" + values + "]}}\n",
          "1000000000");
  std::string forty;
  for (int i = 0; i < 40; ++i) forty += (i ? ", " : "") + std::to_string(i);
  refused("  - {name: a, grid: {seed: [" + forty +
              "]}, random: {samples: 100000, parameters: {camera.realism.noise_sigma: {uniform: "
              "[0, 5]}}}}\n",
          "4000000");
  // The count is over all blocks.
  refused(
      "  - {name: a, random: {samples: 100000, parameters: {seed: {choice: [1, 2]}}}}\n"
      "  - {name: b, grid: {seed: [3]}}\n",
      "100001");
}

TEST(SweepConfig, EachDistinctCombinationIsCheckedNotEachAxisAlone) {
  const auto dir = testing::FreshDir("sweep_combination");
  // Each value is valid alone; a trace rate above the control rate is not (episode 2).
  try {
    LoadSweepConfig(testing::WriteSweep(
        dir,
        "  - {name: a, grid: {controller.rate_hz: [1000, 100], output.trace_rate_hz: [100, "
        "500]}}\n"));
    ADD_FAILURE() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("episode 3 is not a valid scenario"), std::string::npos)
        << e.what();
  }
  // An error on a line of the base file names that line (not a copy's line 1).
  try {
    LoadSweepConfig(testing::WriteSweep(dir, "  - {name: a, grid: {controller.rate_hz: [300]}}\n"));
    ADD_FAILURE() << "accepted";
  } catch (const ConfigError& e) {
    const std::string fig4 = (testing::SourceRoot() / "experiments" / "fig4.yaml").string();
    const std::string text = testing::ReadFile(fig4);
    const int line = 1 + static_cast<int>(std::count(
                             text.begin(), text.begin() + text.find("controller:"), '\n'));
    EXPECT_NE(std::string(e.what()).find(fig4 + ":" + std::to_string(line) + ": key 'controller'"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace vfg::sweep
