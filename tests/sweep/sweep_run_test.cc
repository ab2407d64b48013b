// `vfgrasp sweep` end to end: smoke, resume after an interruption, shards + merge, workers.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/files.h"
#include "support/poll.h"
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

// Runs vfgrasp with `args` (or `program` with them) in a process group of its own, in the folder
// `cwd` (empty: this one); returns its pid.
pid_t Spawn(const std::vector<std::string>& args, const fs::path& cwd = {},
            const std::string& program = VFGRASP_EXECUTABLE) {
  std::vector<std::string> all = {program};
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
  if (!cwd.empty()) posix_spawn_file_actions_addchdir_np(&actions, cwd.c_str());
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
int VfgraspIn(const fs::path& cwd, const std::vector<std::string>& args) {
  return Wait(Spawn(args, cwd));
}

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

// True once `pid` is `vfgrasp run` (exec'd after the fork), as Slurm's signal finds it.
bool IsEpisodeRun(pid_t pid) {
  return testing::ReadFile(fmt::format("/proc/{}/cmdline", pid)).find(std::string("\0run\0", 5)) !=
         std::string::npos;
}

// Waits up to 60 s for `parent` to have a running child (with `exec`: one that is `vfgrasp
// run`); returns it (0 on time-out).
pid_t WaitForChild(pid_t parent, bool exec = false) {
  pid_t child = 0;
  testing::PollUntil([&] {
    for (const pid_t c : ChildrenOf(parent))
      if (!exec || IsEpisodeRun(c)) child = c;
    return child != 0;
  });
  return child;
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
  ASSERT_TRUE(testing::PollUntil([&] { return IsFinished(out, episodes[0]); }));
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
  // Killed while a child runs an episode; the children die with it (PR_SET_PDEATHSIG), each
  // once the kernel delivers its signal: polled until none is left.
  ASSERT_NE(WaitForChild(pid, /*exec=*/true), 0);
  ::kill(pid, SIGKILL);
  Wait(pid);
  EXPECT_TRUE(testing::PollUntil([&] { return !AnyProcessMentions(out.string()); }))
      << "a vfgrasp run of the killed sweep lives on";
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
  // Once it is `vfgrasp run` (exec'd), as Slurm's signal finds it.
  const pid_t child = WaitForChild(pid, /*exec=*/true);
  ASSERT_NE(child, 0);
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

// Part of issue 24 (ids from content, not paths): the same sweep spelled differently, moved, run
// from other folders, run as a Slurm array, and folders written with path-based ids.

// The smoke sweep of kBlocks in `dir`, its base named relative to `dir` (as the shipped sweeps do).
fs::path WriteRelativeSweep(const fs::path& dir) {
  fs::create_directories(dir);
  const fs::path base = fs::relative(testing::SourceRoot() / "experiments" / "fig4.yaml", dir);
  std::string text = testing::ReadFile(testing::WriteSweep(dir, kBlocks));
  const std::size_t at = text.find("base: "), end = text.find('\n', at);
  text.replace(at, end - at, "base: " + base.string());
  return testing::WriteFile(dir / "sweep.yaml", text);
}

// The path-based id of vfgrasp before content ids (FNV-1a of the base as spelled, then each
// override, each ended by 0xff), as an old folder holds it.
std::string OldPathId(const std::string& base, const std::vector<std::string>& overrides) {
  std::uint64_t h = 1469598103934665603ULL;
  const auto mix = [&](const std::string& s) {
    for (unsigned char ch : s) h = (h ^ ch) * 1099511628211ULL;
    h = (h ^ 0xff) * 1099511628211ULL;
  };
  mix(base);
  for (const std::string& o : overrides) mix(o);
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(h));
  return text;
}

// Rewrites a finished sweep folder as vfgrasp before content ids wrote it: each params.json and
// sweep.json with the path-based id of `base` (the spelling that run used), no id_scheme.
void MakeOldSchemeFolder(const fs::path& out, const std::string& base) {
  std::map<std::string, std::string> old_ids;  // id as written -> path-based id
  for (const auto& entry : fs::directory_iterator(out / "episodes")) {
    const fs::path file = entry.path() / "params.json";
    nlohmann::json p = nlohmann::json::parse(testing::ReadFile(file));
    p.erase("id_scheme");
    const std::string old = OldPathId(base, p.at("overrides").get<std::vector<std::string>>());
    old_ids[p.at("id")] = old;
    p["id"] = old;
    WriteFileAtomically(file, p.dump(2) + "\n");
  }
  nlohmann::json manifest = nlohmann::json::parse(testing::ReadFile(out / "sweep.json"));
  for (auto& id : manifest["episodes"])
    if (old_ids.count(id)) id = old_ids.at(id);
  WriteFileAtomically(out / "sweep.json", manifest.dump(2) + "\n");
}

// Every summary.json of a sweep folder, by episode (a rerun episode gets a new wall time).
std::map<std::string, std::string> Summaries(const fs::path& out) {
  std::map<std::string, std::string> s;
  for (const auto& entry : fs::directory_iterator(out / "episodes"))
    s[entry.path().filename().string()] = testing::ReadFile(entry.path() / "summary.json");
  return s;
}

TEST_F(SweepRun, TheSameSweepFromTwoFoldersWithRelativeAndAbsolutePathsHasTheSameIds) {
  const fs::path a = dir / "project" / "a", other = dir / "elsewhere";
  const fs::path relative_file = WriteRelativeSweep(a);
  fs::create_directories(other);
  // Relative paths from the sweep's folder; absolute ones from another folder.
  ASSERT_EQ(VfgraspIn(a, {"sweep", "sweep.yaml", "--smoke", "--quiet", "--out", "out"}), 0);
  ASSERT_EQ(VfgraspIn(other, {"sweep", relative_file.string(), "--smoke", "--quiet", "--out",
                              (dir / "absolute").string()}),
            0);
  EXPECT_EQ(Results(a / "out"), Results(dir / "absolute"));
  // The project moved: the same files elsewhere, the base named by its absolute path.
  const std::vector<EpisodeSpec> here = SmokeEpisodes(LoadSweepConfig(relative_file));
  const std::vector<EpisodeSpec> moved = SmokeEpisodes(LoadSweepConfig(file));
  ASSERT_EQ(here.size(), moved.size());
  for (std::size_t i = 0; i < here.size(); ++i) EXPECT_EQ(here[i].id, moved[i].id) << i;
  // Each folder resumes from the other's spelling: nothing runs again.
  const auto before = Summaries(a / "out");
  EXPECT_EQ(VfgraspIn(other, {"sweep", relative_file.string(), "--smoke", "--quiet", "--out",
                              (a / "out").string()}),
            0);
  EXPECT_EQ(Summaries(a / "out"), before);
  EXPECT_EQ(
      Vfgrasp({"sweep", file.string(), "--smoke", "--quiet", "--out", (dir / "absolute").string()}),
      0);
}

TEST_F(SweepRun, AFolderWrittenWithPathBasedIdsResumesAndTakesTheContentIds) {
  const fs::path a = dir / "a";
  WriteRelativeSweep(a);
  ASSERT_EQ(VfgraspIn(a, {"sweep", "sweep.yaml", "--smoke", "--quiet", "--out", "out"}), 0);
  const std::string results = Results(a / "out");
  const auto summaries = Summaries(a / "out");
  const SweepConfig config = LoadSweepConfig(a / "sweep.yaml");
  // As the earlier vfgrasp wrote it, run the same way: the base spelled as the sweep file's
  // folder as given ("") joined with the file's relative base.
  MakeOldSchemeFolder(
      a / "out", fs::relative(testing::SourceRoot() / "experiments" / "fig4.yaml", a).string());
  ASSERT_EQ(VfgraspIn(a, {"sweep", "sweep.yaml", "--smoke", "--quiet", "--out", "out"}), 0);
  EXPECT_EQ(Summaries(a / "out"), summaries);  // nothing ran again
  EXPECT_EQ(Results(a / "out"), results);      // with the content ids
  for (const EpisodeSpec& e : SmokeEpisodes(config)) {
    const nlohmann::json p =
        nlohmann::json::parse(testing::ReadFile(EpisodeDir(a / "out", e.index) / "params.json"));
    EXPECT_EQ(p.at("id"), e.id);
    EXPECT_EQ(p.at("id_scheme"), kEpisodeIdScheme);
  }
  EXPECT_EQ(Vfgrasp({"status", (a / "out").string()}), 0);
  // An old folder of another base (its ids hash another path) is refused; nothing changes.
  MakeOldSchemeFolder(a / "out", "/elsewhere/fig4.yaml");
  const std::string manifest = testing::ReadFile(a / "out" / "sweep.json");
  EXPECT_EQ(VfgraspIn(a, {"sweep", "sweep.yaml", "--smoke", "--quiet", "--out", "out"}), 2);
  EXPECT_EQ(testing::ReadFile(a / "out" / "sweep.json"), manifest);
}

TEST_F(SweepRun, ASlurmRunFolderResumesLocallyWithTheSameIds) {
  const fs::path a = dir / "a";
  WriteRelativeSweep(a);
  ASSERT_EQ(VfgraspIn(a, {"sweep", "sweep.yaml", "--smoke", "--quiet", "--out", "local"}), 0);
  // The array's scripts (absolute paths) run as their tasks, then the merge.
  ASSERT_EQ(VfgraspIn(a, {"sweep", "sweep.yaml", "--smoke", "--out", "array", "--slurm", "--tasks",
                          "2", "--dry-run"}),
            0);
  for (const char* task : {"0", "1"}) {
    ::setenv("SLURM_ARRAY_TASK_ID", task, 1);
    EXPECT_EQ(Wait(Spawn({(a / "array" / "slurm" / "array.sbatch").string()}, {}, "/bin/bash")), 0);
    ::unsetenv("SLURM_ARRAY_TASK_ID");
  }
  EXPECT_EQ(Wait(Spawn({(a / "array" / "slurm" / "merge.sbatch").string()}, {}, "/bin/bash")), 0);
  EXPECT_EQ(Results(a / "array"), Results(a / "local"));
  // Resumed locally, with the relative spelling: nothing runs again.
  const auto summaries = Summaries(a / "array");
  EXPECT_EQ(VfgraspIn(a, {"sweep", "sweep.yaml", "--smoke", "--quiet", "--out", "array"}), 0);
  EXPECT_EQ(Summaries(a / "array"), summaries);
  EXPECT_EQ(Results(a / "array"), Results(a / "local"));
}

}  // namespace
}  // namespace vfg::sweep
