// `vfgrasp run` end to end: outputs, exit codes, and bad input that writes nothing.

#include "app/run_command.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <regex>

#include "core/error.h"
#include "support/paper_fixture.h"
#include "support/poll.h"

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

// A run with a camera draws timeline.png (positions, attitudes, availability and the control
// target against time) and links it from summary.json; none is named after a figure of the paper.
TEST(RunCommand, ACameraRunDrawsItsTimeline) {
  const auto dir = testing::FreshDir("run_timeline");
  RunOptions options;
  options.scenario = ShortScenario(dir, "fig4.yaml", 0.5);
  options.out = dir / "out";
  options.quiet = true;
  options.no_video = true;
  EXPECT_EQ(RunCommand(options), 0);
  EXPECT_TRUE(std::filesystem::is_regular_file(dir / "out" / "timeline.png"));
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / "fig4.png"));
  const auto summary = nlohmann::json::parse(testing::ReadFile(dir / "out" / "summary.json"));
  EXPECT_EQ(summary["timeline"], "timeline.png");
  EXPECT_EQ(summary["plot"], "plot.png");
  EXPECT_FALSE(summary.contains("fig4"));
  std::filesystem::remove_all(dir);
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
  // Kill it (SIGKILL: no clean-up) while it is simulating into its staging folder: once the
  // episode has opened its video there.
  ASSERT_TRUE(testing::PollUntil([&] {
    const std::vector<fs::path> staging = StagingFolders(out);
    return staging.size() == 1 && fs::exists(staging[0] / "camera.mp4");
  })) << "the run never wrote camera.mp4 into its staging folder";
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

// Part "Paths and messages" of issue 24: stop signals, a file size limit, --quiet, a deleted
// current folder.

// Removes a test's folder unless the test failed (then it says where it is).
void CleanUp(const fs::path& dir) {
  if (::testing::Test::HasFailure()) {
    std::printf("kept %s\n", dir.c_str());
    return;
  }
  fs::remove_all(dir);
}

// Starts `vfgrasp ARGS` with stdout and stderr into `log`, under a file size limit (0: none).
pid_t Start(const std::vector<std::string>& args, const fs::path& log, rlim_t file_limit = 0) {
  std::vector<std::string> all = {VFGRASP_EXECUTABLE};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string log_path = log.string();
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd < 0 || dup2(fd, 1) < 0 || dup2(fd, 2) < 0) _exit(126);
    const struct rlimit limit = {file_limit, file_limit};
    if (file_limit > 0 && setrlimit(RLIMIT_FSIZE, &limit) != 0) _exit(126);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

// The wait status of `pid`, or -1 if it is still running after `timeout` (then it is killed).
int WaitAtMost(pid_t pid, std::chrono::seconds timeout) {
  int status = 0;
  if (testing::PollUntil([&] { return waitpid(pid, &status, WNOHANG) != 0; }, timeout))
    return status;
  kill(pid, SIGKILL);
  waitpid(pid, &status, 0);
  return -1;
}

TEST(RunCommand, AStopSignalRemovesTheStagingFolderAndEndsByTheSignal) {
  const auto dir = testing::FreshDir("run_signal");
  const auto scenario = ShortScenario(dir, "paper_ground_truth.yaml", 60.0);
  for (const int sig : {SIGINT, SIGTERM}) {
    const fs::path out = dir / ("out" + std::to_string(sig));
    const pid_t pid =
        Start({"run", scenario.string(), "--quiet", "--out", out.string()}, dir / "log.txt");
    ASSERT_GT(pid, 0);
    ASSERT_TRUE(testing::PollUntil([&] { return StagingFolders(out).size() == 1; }))
        << "no staging folder appeared";
    kill(pid, sig);
    const int status = WaitAtMost(pid, std::chrono::seconds(60));
    ASSERT_NE(status, -1) << "still running after the signal";
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == sig) << "wait status " << status;
    EXPECT_TRUE(StagingFolders(out).empty()) << "signal " << sig;
    EXPECT_FALSE(fs::exists(out));
  }
  CleanUp(dir);
}

TEST(RunCommand, AFileSizeLimitIsAWriteErrorThatNamesTheFileAndLeavesNothing) {
  const auto dir = testing::FreshDir("run_fsize");
  const auto scenario = ShortScenario(dir, "paper_ground_truth.yaml", 3.0);
  const fs::path out = dir / "out", log = dir / "log.txt";
  // trace.csv of 3 s passes 64 KiB; the log stays below it.
  const pid_t pid = Start(
      {"run", scenario.string(), "--quiet", "--no-video", "--out", out.string()}, log, 64 << 10);
  const int status = WaitAtMost(pid, std::chrono::seconds(120));
  ASSERT_TRUE(WIFEXITED(status)) << "wait status " << status << ": " << testing::ReadFile(log);
  EXPECT_EQ(WEXITSTATUS(status), 2);
  const std::string text = testing::ReadFile(log);
  EXPECT_NE(text.find("error: "), std::string::npos) << text;
  EXPECT_NE(text.find("trace.csv: cannot be written: File too large"), std::string::npos) << text;
  EXPECT_NE(text.find("ulimit -f"), std::string::npos) << text;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_TRUE(StagingFolders(out).empty());
  CleanUp(dir);
}

TEST(RunCommand, QuietPrintsNothingEvenForADroppedRun) {
  const auto dir = testing::FreshDir("run_quiet");
  const auto scenario = ShortScenario(dir, "paper_table2.yaml", 4.0);
  const fs::path log = dir / "log.txt";
  const pid_t pid =
      Start({"run", scenario.string(), "--quiet", "--out", (dir / "out").string()}, log);
  const int status = WaitAtMost(pid, std::chrono::seconds(120));
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1);  // dropped: the exit code and summary.json say so
  EXPECT_EQ(testing::ReadFile(log), "");
  EXPECT_TRUE(fs::exists(dir / "out" / "summary.json"));
  CleanUp(dir);
}

TEST(RunCommand, ADeletedCurrentFolderOrALinkAsOutIsClear) {
  const auto dir = testing::FreshDir("run_gone_cwd");
  const auto scenario = ShortScenario(dir, "paper_ground_truth.yaml", 0.05);
  const std::string run = std::string(VFGRASP_EXECUTABLE) + " run " + scenario.string();
  const auto shell = [&](const std::string& command) {
    const int status = std::system(
        ("cd " + dir.string() + " && " + command + " 2>" + dir.string() + "/err.txt").c_str());
    return std::pair{WIFEXITED(status) ? WEXITSTATUS(status) : -1,
                     testing::ReadFile(dir / "err.txt")};
  };
  // Relative --out (or the default results/NAME) and a relative scenario, from a deleted folder.
  for (const std::string& args :
       {std::string(" --out rel"), std::string(""), std::string(" --out ../x")}) {
    const auto [code, err] = shell("mkdir gone && cd gone && rmdir ../gone && " + run + args);
    EXPECT_EQ(code, 2) << args << ": " << err;
    EXPECT_EQ(err.rfind("error: ", 0), 0u) << err;
    EXPECT_NE(err.find("the current folder cannot be found"), std::string::npos) << err;
  }
  const auto [code, err] = shell("mkdir gone && cd gone && rmdir ../gone && " +
                                 std::string(VFGRASP_EXECUTABLE) + " run s.yaml");
  EXPECT_EQ(code, 2) << err;
  EXPECT_NE(err.find("current folder was deleted or moved"), std::string::npos) << err;
  // A link to a folder as --out: the run goes into the folder.
  fs::create_directories(dir / "real");
  fs::create_directory_symlink("real", dir / "link");
  EXPECT_EQ(shell(run + " --quiet --out link").first, 0);
  EXPECT_TRUE(fs::exists(dir / "real" / "summary.json"));
  EXPECT_TRUE(fs::is_symlink(dir / "link"));
  CleanUp(dir);
}

}  // namespace
}  // namespace vfg::app
