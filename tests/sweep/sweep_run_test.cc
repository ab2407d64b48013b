// `vfgrasp sweep` end to end: smoke, resume after an interruption, shards + merge, workers.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <sstream>
#include <thread>

#include "sweep/sweep_config.h"
#include "sweep/sweep_runner.h"
#include "sweep_test_support.h"

extern char** environ;

namespace vfg::sweep {
namespace {

namespace fs = std::filesystem;

const char* kBlocks = R"(
  - name: outage
    grid:
      controller.variant: [paper, grasp_only]
      outage.duration_s: [0.3, 0.6]
    random: {samples: 1, seed: 5, parameters: {outage.onset_s: {uniform: [0.2, 0.4]}}}
  - name: noise
    grid: {camera.realism.noise_sigma: [8], seed: [1, 2]}
)";

// Runs vfgrasp with `args` in a process group of its own; returns its pid.
pid_t Spawn(const std::vector<std::string>& args) {
  std::vector<std::string> all = {VFGRASP_EXECUTABLE};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attr, 0);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  EXPECT_EQ(posix_spawn(&pid, argv[0], &actions, &attr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  return pid;
}

// The hidden entries of out/episodes (logs, staging folders), separated by spaces.
std::string HiddenEntries(const fs::path& out) {
  std::string hidden;
  for (const auto& entry : fs::directory_iterator(out / "episodes"))
    if (entry.path().filename().string()[0] == '.')
      hidden += entry.path().filename().string() + " ";
  return hidden;
}

int Wait(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

int Vfgrasp(const std::vector<std::string>& args) { return Wait(Spawn(args)); }

// results.csv without its last column (wall time, the one machine-dependent value).
std::string Results(const fs::path& dir) {
  std::istringstream in(testing::ReadFile(dir / "results.csv"));
  std::string line, out;
  while (std::getline(in, line)) out += line.substr(0, line.rfind(',')) + "\n";
  return out;
}

int Rows(const fs::path& dir) {
  const std::string r = Results(dir);
  return static_cast<int>(std::count(r.begin(), r.end(), '\n')) - 1;
}

// Pids of the live processes whose parent is `parent`.
std::vector<pid_t> ChildrenOf(pid_t parent) {
  std::vector<pid_t> children;
  for (const auto& entry : fs::directory_iterator("/proc")) {
    const std::string name = entry.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::istringstream stat(testing::ReadFile(entry.path() / "stat"));
    std::string pid, comm, state;
    pid_t ppid = 0;
    // pid (comm) state ppid ...; comm has no spaces here ("vfgrasp").
    if (stat >> pid >> comm >> state >> ppid && ppid == parent && state != "Z")
      children.push_back(static_cast<pid_t>(std::stol(pid)));
  }
  return children;
}

// True if a live process has `needle` in its command line.
bool AnyProcessMentions(const std::string& needle) {
  for (const auto& entry : fs::directory_iterator("/proc")) {
    const std::string name = entry.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::string cmdline = testing::ReadFile(entry.path() / "cmdline");
    std::replace(cmdline.begin(), cmdline.end(), '\0', ' ');
    const std::string stat = testing::ReadFile(entry.path() / "stat");
    if (cmdline.find(needle) != std::string::npos && stat.find(") Z ") == std::string::npos)
      return true;
  }
  return false;
}

// Waits up to 60 s for `parent` to have a running child; returns it (0 on time-out).
pid_t WaitForChild(pid_t parent) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < deadline) {
    if (const std::vector<pid_t> c = ChildrenOf(parent); !c.empty()) return c.front();
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return 0;
}

class SweepRun : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = testing::FreshDir(std::string("sweep_run_") +
                            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    file = testing::WriteSweep(dir, kBlocks);
  }
  fs::path dir, file;
};

TEST_F(SweepRun, SmokeRunsAFewShortEpisodesEndToEnd) {
  EXPECT_EQ(
      Vfgrasp({"sweep", file.string(), "--smoke", "--quiet", "--out", (dir / "smoke").string()}),
      0);
  EXPECT_EQ(Rows(dir / "smoke"), 2);
  EXPECT_TRUE(fs::exists(dir / "smoke" / "report.md"));
  EXPECT_TRUE(fs::exists(dir / "smoke" / "sweep.json"));
  EXPECT_NE(Results(dir / "smoke").find(",ok,"), std::string::npos);
}

TEST_F(SweepRun, OneAndTwoWorkersGiveTheSameResultsAndShardsMergeToTheSame) {
  EXPECT_EQ(Vfgrasp({"sweep", file.string(), "--quiet", "--workers", "1", "--out",
                     (dir / "w1").string()}),
            0);
  EXPECT_EQ(Vfgrasp({"sweep", file.string(), "--quiet", "--workers", "2", "--out",
                     (dir / "w2").string()}),
            0);
  EXPECT_EQ(Rows(dir / "w1"), 6);
  EXPECT_EQ(Results(dir / "w1"), Results(dir / "w2"));
  EXPECT_TRUE(fs::exists(dir / "w1" / "report.md"));
  // Two shards in two folders, merged into a third.
  EXPECT_EQ(Vfgrasp({"sweep", file.string(), "--quiet", "--shard", "0/2", "--out",
                     (dir / "s0").string()}),
            0);
  EXPECT_EQ(Vfgrasp({"sweep", file.string(), "--quiet", "--shard", "1/2", "--out",
                     (dir / "s1").string()}),
            0);
  EXPECT_EQ(Rows(dir / "s0"), 3);
  EXPECT_FALSE(fs::exists(dir / "s0" / "report.md"));  // incomplete alone
  EXPECT_EQ(Vfgrasp({"merge", (dir / "s0").string(), (dir / "s1").string(), "--quiet", "--out",
                     (dir / "merged").string()}),
            0);
  EXPECT_EQ(Results(dir / "merged"), Results(dir / "w1"));
  EXPECT_TRUE(fs::exists(dir / "merged" / "report.md"));
}

TEST_F(SweepRun, ResumesAfterAnInterruptionWithoutLostOrDuplicatedRows) {
  const fs::path out = dir / "out";
  const pid_t pid = Spawn({"sweep", file.string(), "--quiet", "--out", out.string()});
  // Interrupt (as Ctrl-C does: the whole process group) once the first episode is finished.
  const SweepConfig config = LoadSweepConfig(file);
  const std::vector<EpisodeSpec> episodes = EnumerateEpisodes(config);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (!IsFinished(out, episodes[0]) && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_TRUE(IsFinished(out, episodes[0]));
  killpg(pid, SIGINT);
  EXPECT_EQ(Wait(pid), 130);
  const int finished_before = Rows(out);
  EXPECT_GE(finished_before, 1);
  EXPECT_LT(finished_before, 6);
  const auto first_time = fs::last_write_time(EpisodeDir(out, 0) / "summary.json");
  // Resume: the finished episodes are kept, the rest run, every episode appears once.
  EXPECT_EQ(Vfgrasp({"sweep", file.string(), "--quiet", "--out", out.string()}), 0);
  EXPECT_EQ(Rows(out), 6);
  EXPECT_EQ(fs::last_write_time(EpisodeDir(out, 0) / "summary.json"), first_time);
  for (const auto& entry : fs::directory_iterator(out / "episodes"))
    EXPECT_NE(entry.path().filename().string()[0], '.') << "leftover " << entry.path();
  // The same rows as an uninterrupted run.
  EXPECT_EQ(Vfgrasp({"sweep", file.string(), "--quiet", "--out", (dir / "clean").string()}), 0);
  EXPECT_EQ(Results(out), Results(dir / "clean"));
}

TEST_F(SweepRun, SweepKilledWithSigkillLeavesNoChildAndResumes) {
  const fs::path out = dir / "out";
  const pid_t pid =
      Spawn({"sweep", file.string(), "--quiet", "--workers", "2", "--out", out.string()});
  ASSERT_NE(WaitForChild(pid), 0);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  ::kill(pid, SIGKILL);
  Wait(pid);
  std::this_thread::sleep_for(std::chrono::seconds(1));
  EXPECT_FALSE(AnyProcessMentions(out.string())) << "a vfgrasp run of the killed sweep lives on";
  // No episode folder without its params.json (a child that committed after the sweep died).
  for (const auto& entry : fs::directory_iterator(out / "episodes")) {
    if (entry.path().filename().string()[0] == '.') continue;
    EXPECT_TRUE(fs::exists(entry.path() / "params.json")) << entry.path();
  }
  // The rerun completes: every episode once, and the killed run's logs are gone.
  EXPECT_EQ(Vfgrasp({"sweep", file.string(), "--quiet", "--out", out.string()}), 0);
  EXPECT_EQ(Rows(out), 6);
  EXPECT_EQ(Results(out).find(",error,"), std::string::npos);
  EXPECT_EQ(HiddenEntries(out), "");
}

// Slurm's scancel and Ctrl-C signal the children too, maybe before the sweep: a child ended by
// SIGTERM is a stop, not a crash.
TEST_F(SweepRun, AChildEndedBySigtermStopsTheSweepAndItsEpisodeStaysUnfinished) {
  const fs::path out = dir / "out";
  const pid_t pid = Spawn({"sweep", file.string(), "--quiet", "--out", out.string()});
  const pid_t child = WaitForChild(pid);
  ASSERT_NE(child, 0);
  // Once it is `vfgrasp run` (exec'd), as Slurm's signal finds it.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (
      testing::ReadFile(fmt::format("/proc/{}/cmdline", child)).find(std::string("\0run\0", 5)) ==
          std::string::npos &&
      std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ::kill(child, SIGTERM);
  EXPECT_EQ(Wait(pid), 130);
  EXPECT_EQ(HiddenEntries(out), "");  // the stopped episode's log is not left behind
  EXPECT_LT(Rows(out), 6);
  EXPECT_EQ(Results(out).find(",error,"), std::string::npos);
  EXPECT_EQ(Vfgrasp({"sweep", file.string(), "--quiet", "--out", out.string()}), 0);
  EXPECT_EQ(Rows(out), 6);
  EXPECT_EQ(Results(out).find(",error,"), std::string::npos);
}

TEST_F(SweepRun, ACrashedEpisodeIsRetriedOnResumeUnlessNoRetry) {
  const fs::path out = dir / "out";
  const pid_t pid = Spawn({"sweep", file.string(), "--quiet", "--out", out.string()});
  const pid_t child = WaitForChild(pid);
  ASSERT_NE(child, 0);
  ::kill(child, SIGKILL);  // the episode's process crashes
  Wait(pid);
  EXPECT_EQ(Rows(out), 6);
  EXPECT_NE(Results(out).find(",error,"), std::string::npos);
  // --no-retry keeps the error; a plain rerun runs the episode again.
  EXPECT_EQ(Vfgrasp({"sweep", file.string(), "--quiet", "--no-retry", "--out", out.string()}), 0);
  EXPECT_NE(Results(out).find(",error,"), std::string::npos);
  EXPECT_EQ(Vfgrasp({"sweep", file.string(), "--quiet", "--out", out.string()}), 0);
  EXPECT_EQ(Rows(out), 6);
  EXPECT_EQ(Results(out).find(",error,"), std::string::npos);
}

TEST_F(SweepRun, AChangedSweepFileIsNotMixedIntoOldResults) {
  EXPECT_EQ(Vfgrasp({"sweep", file.string(), "--smoke", "--quiet", "--out", (dir / "a").string()}),
            0);
  testing::WriteSweep(dir, kBlocks, 2.0);  // different fixed duration: different episodes
  EXPECT_EQ(Vfgrasp({"sweep", file.string(), "--smoke", "--quiet", "--out", (dir / "a").string()}),
            2);
}

}  // namespace
}  // namespace vfg::sweep
