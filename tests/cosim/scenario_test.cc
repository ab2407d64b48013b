// Scenario files: defaults, and every kind of bad input ends in a ConfigError naming file, line
// and key.

#include "cosim/scenario.h"

#include <gtest/gtest.h>

#include <regex>

#include "support/paper_fixture.h"

namespace vfg::cosim {
namespace {

class ScenarioFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    base = testing::ReadFile(testing::SourceRoot() / "experiments" / "paper_ground_truth.yaml");
    dir = testing::FreshDir("scenario");
    // Asset paths in the scenario are relative to its file: keep them valid from the temp dir.
    base = std::regex_replace(base, std::regex("\\.\\./assets/"),
                              (testing::SourceRoot() / "assets").string() + "/");
  }
  // Writes the base scenario with `from` replaced by `to` and tries to load it.
  ConfigError LoadExpectingError(const std::string& from, const std::string& to) {
    const std::size_t at = base.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    std::string text = base;
    text.replace(at, from.size(), to);
    const auto file = testing::WriteFile(dir / "bad.yaml", text);
    try {
      LoadScenario(file);
    } catch (const ConfigError& e) {
      EXPECT_EQ(e.file(), file.string());
      return e;
    }
    ADD_FAILURE() << "no ConfigError for " << to;
    return ConfigError("", 0, "", "");
  }
  std::string base;
  std::filesystem::path dir;
};

TEST_F(ScenarioFiles, ShippedScenariosLoad) {
  for (const char* name : {"paper_ground_truth.yaml", "paper_table2.yaml"}) {
    const Scenario s = LoadScenario(testing::SourceRoot() / "experiments" / name);
    EXPECT_EQ(s.initial.q, testing::Table3Q());
    EXPECT_EQ(s.initial.object_position, testing::Table3X());
    EXPECT_DOUBLE_EQ(s.physics.dt_s, 5e-4);
    EXPECT_DOUBLE_EQ(s.controller.rate_hz, 1000);
  }
  const Scenario table2 = LoadScenario(testing::SourceRoot() / "experiments" / "paper_table2.yaml");
  EXPECT_DOUBLE_EQ(table2.controller.finger_damping_scale, 1.0);
  EXPECT_DOUBLE_EQ(table2.controller.arm_damping_scale, 1.0);
  EXPECT_DOUBLE_EQ(table2.physics.contact.rolling_mu_m, 0.0);
}

// fig4 names its vision file (`vision: FILE`); an override reaches one key of it and the file's
// other keys stay (the file's decimate 2 differs from the built-in 1).
TEST_F(ScenarioFiles, AnOverrideReachesAKeyOfTheVisionFile) {
  const auto fig4 = testing::SourceRoot() / "experiments" / "fig4.yaml";
  const Scenario given = LoadScenario(fig4);
  EXPECT_EQ(given.estimation.vision.value.detector.decimate, 2.0);
  const Scenario set =
      LoadScenario(fig4, std::vector<std::string>{"estimation.vision.pose.max_hamming=2"});
  EXPECT_EQ(set.estimation.vision.value.pose.max_hamming, 2);
  EXPECT_EQ(set.estimation.vision.value.detector.decimate, 2.0);
  EXPECT_EQ(set.estimation.vision.file, given.estimation.vision.file);
  EXPECT_EQ(given.estimation.vision.value.pose.max_hamming, 0);
  // A number on the way is not a file: the override is refused as before.
  EXPECT_THROW(LoadScenario(fig4, std::vector<std::string>{"duration_s.x=1"}), ConfigError);
}

TEST_F(ScenarioFiles, UnknownKeyIsNamedWithItsLine) {
  const ConfigError e = LoadExpectingError("  K_o: 0.238\n", "  K_o: 0.238\n  K_0: 0.3\n");
  EXPECT_EQ(e.key(), "controller.K_0");
  EXPECT_GT(e.line(), 1);
  EXPECT_NE(std::string(e.what()).find("unknown key"), std::string::npos);
  EXPECT_EQ(LoadExpectingError("seed: 1\n", "seed: 1\nduraton_s: 5\n").key(), "duraton_s");
}

TEST_F(ScenarioFiles, WrongTypesAndImpossibleValues) {
  EXPECT_EQ(LoadExpectingError("  dt_s: 0.0005", "  dt_s: fast").key(), "physics.dt_s");
  EXPECT_EQ(LoadExpectingError("  dt_s: 0.0005", "  dt_s: -0.001").key(), "physics.dt_s");
  EXPECT_EQ(LoadExpectingError("  dt_s: 0.0005", "  dt_s: 0.0003").key(), "controller");
  EXPECT_EQ(LoadExpectingError("duration_s: 90.0", "duration_s: 0").key(), "duration_s");
  EXPECT_EQ(LoadExpectingError("  stiffness_k: 1.0e5", "  stiffness_k: 0").key(),
            "contact.stiffness_k");
  EXPECT_EQ(LoadExpectingError("  solver: mlcp", "  solver: magic").key(), "physics.solver");
  EXPECT_EQ(LoadExpectingError("  q_thumb: [1.007, 0.235, -0.771, 1.338, 0.328]",
                               "  q_thumb: [1.007, 0.235]")
                .key(),
            "initial_state.q_thumb");
  EXPECT_EQ(LoadExpectingError("  object_rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]",
                               "  object_rotation: [[1, 0, 0], [0, 2, 0], [0, 0, 1]]")
                .key(),
            "initial_state.object_rotation");
}

TEST_F(ScenarioFiles, MissingAssetNamesThePath) {
  const ConfigError e = LoadExpectingError("prism.urdf", "prism_missing.urdf");
  EXPECT_EQ(e.key(), "model.object");
  EXPECT_NE(std::string(e.what()).find("prism_missing.urdf"), std::string::npos);
}

}  // namespace
}  // namespace vfg::cosim
