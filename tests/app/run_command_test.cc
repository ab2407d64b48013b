// `vfgrasp run` end to end: outputs, exit codes, and bad input that writes nothing.

#include "app/run_command.h"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <nlohmann/json.hpp>
#include <regex>

#include "core/error.h"
#include "support/paper_fixture.h"

namespace vfg::app {
namespace {

// A copy of a shipped scenario with a shorter duration and absolute asset paths.
std::filesystem::path ShortScenario(const std::filesystem::path& dir, const std::string& name,
                                    double duration) {
  std::string text = testing::ReadFile(testing::SourceRoot() / "experiments" / name);
  text = std::regex_replace(text, std::regex("\\.\\./assets/"),
                            (testing::SourceRoot() / "assets").string() + "/");
  text = std::regex_replace(text, std::regex("duration_s: [0-9.]+"),
                            "duration_s: " + std::to_string(duration));
  return testing::WriteFile(dir / name, text);
}

int Exec(const std::string& args) {
  const int status = std::system((std::string(VFGRASP_EXECUTABLE) + " " + args + " >/dev/null 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(RunCommand, WritesTraceSummaryManifestAndPlot) {
  const auto dir = testing::FreshDir("run_ok");
  RunOptions options;
  options.scenario = ShortScenario(dir, "paper_ground_truth.yaml", 3.0);
  options.out = dir / "out";
  options.quiet = true;
  EXPECT_EQ(RunCommand(options), 0);
  for (const char* f : {"trace.csv", "summary.json", "manifest.json", "plot.png"})
    EXPECT_TRUE(std::filesystem::exists(dir / "out" / f)) << f;
  const auto summary = nlohmann::json::parse(testing::ReadFile(dir / "out" / "summary.json"));
  EXPECT_EQ(summary["status"], "ok");
  EXPECT_EQ(summary["grasp_kept"], true);
  for (const char* key : {"final_position_error_m", "final_attitude_error_deg", "min_dr_m",
                          "max_dr_m", "sim_time_s", "wall_time_s", "real_time_factor"})
    EXPECT_TRUE(summary.contains(key)) << key;
  EXPECT_DOUBLE_EQ(summary["sim_time_s"].get<double>(), 3.0);
  const auto manifest = nlohmann::json::parse(testing::ReadFile(dir / "out" / "manifest.json"));
  EXPECT_EQ(manifest["seed"], 1);
  EXPECT_DOUBLE_EQ(manifest["scenario"]["controller"]["finger_damping_scale"].get<double>(), 10.0);
  EXPECT_TRUE(manifest.contains("vfgrasp_version"));
}

TEST(RunCommand, DroppedGraspEndsWithStatusAndNonZeroExit) {
  const auto dir = testing::FreshDir("run_dropped");
  const auto scenario = ShortScenario(dir, "paper_table2.yaml", 4.0);
  EXPECT_EQ(Exec("run " + scenario.string() + " --quiet --out " + (dir / "out").string()), 1);
  const auto summary = nlohmann::json::parse(testing::ReadFile(dir / "out" / "summary.json"));
  EXPECT_EQ(summary["status"], "dropped");
  EXPECT_EQ(summary["grasp_kept"], false);
}

TEST(RunCommand, BadInputWritesNothingAndExitsWithTwo) {
  const auto dir = testing::FreshDir("run_bad");
  std::string text = testing::ReadFile(ShortScenario(dir, "paper_ground_truth.yaml", 1.0));
  text += "unknown_field: 3\n";
  const auto bad = testing::WriteFile(dir / "bad.yaml", text);
  RunOptions options;
  options.scenario = bad;
  options.out = dir / "out";
  EXPECT_THROW(RunCommand(options), vfg::ConfigError);
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
  EXPECT_EQ(Exec("run " + bad.string() + " --out " + (dir / "out2").string()), 2);
  EXPECT_FALSE(std::filesystem::exists(dir / "out2"));
  EXPECT_EQ(Exec("run /nonexistent.yaml"), 2);
  EXPECT_EQ(Exec("frobnicate"), 2);
  EXPECT_EQ(Exec("--help"), 0);
}

}  // namespace
}  // namespace vfg::app
