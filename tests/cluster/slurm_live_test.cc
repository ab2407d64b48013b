// vfgrasp on a live Slurm: a private single-node cluster (munged, slurmctld, slurmd from Debian)
// started by this test and stopped by pid afterwards, even when the test fails. A smoke sweep
// submitted as a 4-task array merges to the local 1-worker run's results; an array task
// cancelled mid-episode and resubmitted loses and duplicates nothing; a dataset made by an array
// equals the unsharded one byte for byte and passes the BOP checks. If Slurm cannot start here,
// every test fails with the daemon's own error.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "app/subprocess.h"
#include "dataset/bop_checks.h"
#include "dataset/dataset_test_support.h"
#include "live_slurm.h"
#include "support/paper_fixture.h"

namespace vfg::testing {
namespace {

namespace fs = std::filesystem;

struct CommandRun {
  int exit_code = -1;
  std::string out, err;
};

CommandRun Vfgrasp(const std::vector<std::string>& args) {
  std::vector<std::string> argv = {VFGRASP_EXECUTABLE};
  argv.insert(argv.end(), args.begin(), args.end());
  const app::ProcessResult r = app::RunProcess(argv);
  return {r.exit_code, r.out, r.err};
}

// vfgrasp with `args`, run in the folder `cwd`.
CommandRun VfgraspIn(const fs::path& cwd, const std::vector<std::string>& args) {
  std::vector<std::string> argv = {"/bin/bash", "-c", "cd \"$0\" && exec \"$@\"", cwd.string(),
                                   VFGRASP_EXECUTABLE};
  argv.insert(argv.end(), args.begin(), args.end());
  const app::ProcessResult r = app::RunProcess(argv);
  return {r.exit_code, r.out, r.err};
}

// results.csv without its last column (wall time, the one machine-dependent value).
std::string Results(const fs::path& dir) {
  std::istringstream in(ReadFile(dir / "results.csv"));
  std::string line, out;
  while (std::getline(in, line)) out += line.substr(0, line.rfind(',')) + "\n";
  return out;
}

nlohmann::json LastSubmission(const fs::path& dir) {
  return ReadJson(dir / "slurm" / "jobs.json").at("submissions").back();
}

const fs::path& SmokeSweep() {
  static const fs::path file = SourceRoot() / "experiments" / "occlusion_sweep.yaml";
  return file;
}

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

class LiveSlurmTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    work_ = FreshDir(fmt::format("slurm_{}", ::getpid()));
    try {
      cluster_ = std::make_unique<LiveSlurm>(work_ / "cluster");
    } catch (const std::exception& e) {
      start_error_ = e.what();
    }
    // The local 1-worker run every array run is compared with.
    local_ = Vfgrasp({"sweep", SmokeSweep().string(), "--smoke", "--workers", "1", "--quiet",
                      "--out", (work_ / "local").string()});
  }
  static void TearDownTestSuite() {
    cluster_.reset();  // stops the daemons and any job left, by pid
    if (::testing::UnitTest::GetInstance()->failed_test_count() == 0) fs::remove_all(work_);
  }
  void SetUp() override {
    ASSERT_TRUE(cluster_) << "a live Slurm did not start on this machine:\n" << start_error_;
    ASSERT_EQ(local_.exit_code, 0) << local_.err;
  }
  // Submits `args` (a vfgrasp command with --slurm) and returns the submission it recorded.
  static nlohmann::json Submit(const std::vector<std::string>& args, const fs::path& dir) {
    const CommandRun r = Vfgrasp(args);
    EXPECT_EQ(r.exit_code, 0) << r.err << r.out;
    EXPECT_NE(r.out.find("submitted array job"), std::string::npos) << r.out;
    return LastSubmission(dir);
  }

  static inline fs::path work_;
  static inline std::unique_ptr<LiveSlurm> cluster_;
  static inline std::string start_error_;
  static inline CommandRun local_;
};

TEST_F(LiveSlurmTest, SmokeSweepAsAFourTaskArrayMergesToTheLocalRun) {
  const fs::path out = work_ / "array";
  const auto start = std::chrono::steady_clock::now();
  const nlohmann::json job = Submit(
      {"sweep", SmokeSweep().string(), "--smoke", "--out", out.string(), "--slurm", "--tasks", "4"},
      out);
  ASSERT_NO_THROW(cluster_->WaitUntilIdle(600));
  const double wall = Seconds(start);
  std::printf("[ slurm    ] 4-task smoke sweep array + merge: %.1f s from sbatch to idle\n", wall);
  RecordProperty("array_wall_time_s", std::to_string(wall));
  const std::string array = job.at("array_job");
  EXPECT_EQ(job.at("tasks"), (std::vector<int>{0, 1, 2, 3}));
  for (int task = 0; task < 4; ++task) {
    EXPECT_EQ(cluster_->JobState(fmt::format("{}_{}", array, task)), "COMPLETED") << task;
    EXPECT_TRUE(fs::exists(out / "slurm" / "logs" /
                           fmt::format("vfgrasp-sweep-occlusion_sweep_{}_{}.out", array, task)));
  }
  EXPECT_EQ(cluster_->JobState(job.at("merge_job")), "COMPLETED") << cluster_->LogTails();
  EXPECT_EQ(Results(out), Results(work_ / "local"));
  EXPECT_TRUE(fs::exists(out / "report.md"));
  EXPECT_EQ(Vfgrasp({"status", out.string()}).exit_code, 0);
  // The sweep spelled relative to the source tree and run from there (the array's scripts name it
  // by its absolute path) has the same ids, and resumes the array's folder running nothing again.
  const std::vector<std::string> relative = {"sweep", "experiments/occlusion_sweep.yaml", "--smoke",
                                             "--quiet", "--out"};
  std::vector<std::string> args = relative;
  args.push_back((work_ / "relative").string());
  const CommandRun here = VfgraspIn(SourceRoot(), args);
  EXPECT_EQ(here.exit_code, 0) << here.err;
  EXPECT_EQ(Results(work_ / "relative"), Results(out));
  const std::string summary = ReadFile(out / "episodes" / "000000" / "summary.json");
  args = relative;
  args.push_back(out.string());
  const CommandRun resumed = VfgraspIn(SourceRoot(), args);
  EXPECT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_EQ(ReadFile(out / "episodes" / "000000" / "summary.json"), summary);
}

TEST_F(LiveSlurmTest, ACancelledTaskIsResubmittedWithoutLostOrDuplicatedEpisodes) {
  const fs::path out = work_ / "cancelled";
  const std::vector<std::string> submit = {
      "sweep", SmokeSweep().string(), "--smoke", "--out", out.string(), "--slurm", "--tasks", "4"};
  const nlohmann::json first = Submit(submit, out);
  // Task 1 runs the list's second episode; cancel it once that episode's `vfgrasp run` started
  // (watched from right after the submission: a 3 s episode may be over within seconds).
  const std::vector<std::string> ids = ReadJson(out / "sweep.json").at("episodes");
  const nlohmann::json rows = ReadJson(work_ / "local" / "sweep.json").at("episodes");
  ASSERT_EQ(ids.size(), 4u);
  ASSERT_EQ(nlohmann::json(ids), rows);
  std::string index_of_task1;
  {
    std::istringstream csv(ReadFile(work_ / "local" / "results.csv"));
    std::string line;
    std::getline(csv, line);
    std::getline(csv, line);
    std::getline(csv, line);  // the second episode's row
    index_of_task1 = line.substr(0, line.find(','));
  }
  const fs::path log = out / "episodes" / fmt::format(".{:06d}.stderr", std::stoi(index_of_task1));
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (!fs::exists(log) && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_TRUE(fs::exists(log)) << "task 1 never started its episode\n" << cluster_->LogTails();
  const std::string task1 = fmt::format("{}_1", first.at("array_job").get<std::string>());
  cluster_->Client({"scancel", task1});
  // While jobs of it are queued (the merge waits for the array), a second submission into the
  // folder is refused.
  const CommandRun early = Vfgrasp(submit);
  EXPECT_EQ(early.exit_code, 2);
  EXPECT_NE(early.err.find("still queued or running"), std::string::npos) << early.err;
  ASSERT_NO_THROW(cluster_->WaitUntilIdle(600));
  EXPECT_EQ(cluster_->JobState(task1), "CANCELLED");
  // The merge ran after the array (afterany) and says the sweep is incomplete.
  EXPECT_EQ(cluster_->JobState(first.at("merge_job")), "FAILED");
  const fs::path episode = out / "episodes" / fmt::format("{:06d}", std::stoi(index_of_task1));
  EXPECT_FALSE(fs::exists(episode / "params.json")) << "the cancelled episode finished anyway";
  for (const auto& e : fs::directory_iterator(out / "episodes")) {
    if (e.path().filename().string()[0] != '.') {
      EXPECT_TRUE(fs::exists(e.path() / "params.json")) << "half episode " << e.path();
    }
  }
  const CommandRun status = Vfgrasp({"status", out.string()});
  std::printf("[ slurm    ] vfgrasp status after the cancel:\n%s", status.out.c_str());
  EXPECT_EQ(status.exit_code, 1);
  EXPECT_NE(status.out.find("3 done, 0 failed, 1 missing"), std::string::npos) << status.out;
  EXPECT_NE(status.out.find("to resubmit (tasks 1 of 4)"), std::string::npos) << status.out;

  // The same command again submits task 1 alone; then the results are the local run's.
  const nlohmann::json second = Submit(submit, out);
  EXPECT_EQ(second.at("tasks"), (std::vector<int>{1}));
  ASSERT_NO_THROW(cluster_->WaitUntilIdle(600));
  EXPECT_EQ(cluster_->JobState(second.at("merge_job")), "COMPLETED");
  EXPECT_EQ(Results(out), Results(work_ / "local"));
  std::set<std::string> indices;
  std::istringstream csv(Results(out));
  std::string line;
  std::getline(csv, line);
  while (std::getline(csv, line))
    EXPECT_TRUE(indices.insert(line.substr(0, line.find(','))).second);
  EXPECT_EQ(indices.size(), 4u);
  // Nothing left to do: a third submission submits nothing.
  const CommandRun third = Vfgrasp(submit);
  EXPECT_EQ(third.exit_code, 0);
  EXPECT_NE(third.out.find("nothing to submit"), std::string::npos) << third.out;
}

TEST_F(LiveSlurmTest, ADatasetArrayEqualsTheUnshardedDatasetAndPassesTheBopChecks) {
  const fs::path file = WriteDatasetFile(work_, "slurm_dataset", SmallRandomisedBody(1.0));
  const CommandRun whole =
      Vfgrasp({"dataset", file.string(), "--quiet", "--out", (work_ / "dataset_whole").string()});
  ASSERT_EQ(whole.exit_code, 0) << whole.err;
  const fs::path out = work_ / "dataset_array";
  const nlohmann::json job =
      Submit({"dataset", file.string(), "--out", out.string(), "--slurm", "--tasks", "2"}, out);
  ASSERT_NO_THROW(cluster_->WaitUntilIdle(600));
  EXPECT_EQ(cluster_->JobState(job.at("merge_job")), "COMPLETED");
  std::map<std::string, std::string> array = ReadTree(out);
  for (auto it = array.begin(); it != array.end();)
    it = it->first.rfind("slurm/", 0) == 0 ? array.erase(it) : std::next(it);
  const std::map<std::string, std::string> expected = ReadTree(work_ / "dataset_whole");
  ASSERT_EQ(array.size(), expected.size());
  for (const auto& [path, bytes] : expected) {
    ASSERT_TRUE(array.count(path)) << path;
    EXPECT_TRUE(array.at(path) == bytes) << path << " differs";
  }
  ExpectBopLayout(out);
  ExpectModelCoversMasksAndMatchesDepth(out);
  ExpectGtInfoIsThePixelCountsOfTheMasks(out);
}

}  // namespace
}  // namespace vfg::testing
