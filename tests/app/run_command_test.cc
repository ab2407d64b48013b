// `vfgrasp run` end to end: outputs, exit codes, and bad input that writes nothing.

#include "app/run_command.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <regex>
#include <thread>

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
  const int status =
      std::system((std::string(VFGRASP_EXECUTABLE) + " " + args + " >/dev/null 2>&1").c_str());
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

namespace vfg::app {
namespace {

namespace fs = std::filesystem;

// Hidden staging folders beside `target` (".NAME.partial-...").
std::vector<fs::path> StagingFolders(const fs::path& target) {
  std::vector<fs::path> found;
  const std::string prefix = "." + target.filename().string() + ".partial-";
  for (const auto& e : fs::directory_iterator(target.parent_path()))
    if (e.path().filename().string().rfind(prefix, 0) == 0) found.push_back(e.path());
  return found;
}

TEST(RunCommand, TheRunAfterAKilledRunRemovesItsStagingFolder) {
  const auto dir = testing::FreshDir("run_killed");
  const auto scenario = ShortScenario(dir, "paper_ground_truth.yaml", 60.0);
  const fs::path out = dir / "out";
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    execl(VFGRASP_EXECUTABLE, VFGRASP_EXECUTABLE, "run", scenario.c_str(), "--quiet", "--out",
          out.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // Kill it (SIGKILL: no clean-up) while it is simulating into its staging folder.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (StagingFolders(out).empty() && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
  ASSERT_EQ(StagingFolders(out).size(), 1u);
  EXPECT_FALSE(fs::exists(out));  // nothing that looks like a result
  // The next run into the same folder removes the dead run's staging folder.
  EXPECT_EQ(Exec("run " + ShortScenario(dir, "paper_ground_truth.yaml", 0.05).string() +
                 " --quiet --out " + out.string()),
            0);
  EXPECT_TRUE(StagingFolders(out).empty());
  EXPECT_TRUE(fs::exists(out / "summary.json"));
}

TEST(RunCommand, OutputPathsAreCheckedBeforeTheRun) {
  const auto dir = testing::FreshDir("run_out_paths");
  const auto scenario = ShortScenario(dir, "paper_ground_truth.yaml", 0.05);
  // A file at --out is refused and kept; a trailing slash or a relative path is fine.
  testing::WriteFile(dir / "file.txt", "keep me");
  EXPECT_EQ(Exec("run " + scenario.string() + " --out " + (dir / "file.txt").string()), 2);
  EXPECT_EQ(testing::ReadFile(dir / "file.txt"), "keep me");
  EXPECT_EQ(Exec("run " + scenario.string() + " --quiet --out " + (dir / "x15").string() + "/"), 0);
  EXPECT_TRUE(fs::exists(dir / "x15" / "summary.json"));
  EXPECT_EQ(Exec("run " + scenario.string() + " --quiet --out ''"), 2);
  EXPECT_EQ(std::system(("cd " + dir.string() + " && " + VFGRASP_EXECUTABLE + " run " +
                         scenario.string() + " --quiet --out rel/out >/dev/null 2>&1")
                            .c_str()),
            0);
  EXPECT_TRUE(fs::exists(dir / "rel" / "out" / "summary.json"));
}

}  // namespace
}  // namespace vfg::app
