// The Slurm submission without a cluster: array lists, the job scripts' lines, bad options
// refused with the option named, and a --dry-run whose scripts, run by bash with the variables
// Slurm would set, do the sweep (the live cluster is in tests/cluster).

#include "app/slurm_submit.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <sstream>

#include "app/subprocess.h"
#include "core/error.h"
#include "sweep/sweep_test_support.h"

namespace vfg::app {
namespace {

namespace fs = std::filesystem;

ArrayJob SweepJob(const fs::path& dir) {
  ArrayJob job;
  job.kind = "sweep";
  job.name = "my sweep";
  job.dir = dir;
  job.task_command = {"/opt/vf grasp/vfgrasp", "sweep", "/data/s.yaml", "--shard", kShardArgument};
  job.merge_command = {"/opt/vf grasp/vfgrasp", "merge", dir.string()};
  job.episodes = 7;
  job.finished = [](int e) { return e == 1 || e == 4; };
  return job;
}

TEST(SlurmSubmit, ArraySpecCompressesRuns) {
  EXPECT_EQ(ArraySpec({0, 1, 2, 3}), "0-3");
  EXPECT_EQ(ArraySpec({1, 3, 5, 6, 7}), "1,3,5-7");
  EXPECT_EQ(ArraySpec({4}), "4");
}

TEST(SlurmSubmit, OnlyTasksWithUnfinishedEpisodesAreSubmitted) {
  const ArrayJob job = SweepJob("/data/out");
  // 3 tasks: task 0 owns 0, 3, 6; task 1 owns 1, 4 (both finished); task 2 owns 2, 5.
  EXPECT_EQ(UnfinishedTasks(job, 3), (std::vector<int>{0, 2}));
  EXPECT_EQ(UnfinishedTasks(job, 7), (std::vector<int>{0, 2, 3, 5, 6}));
}

TEST(SlurmSubmit, ScriptsCarryTheOptionsAndTheShardOfEachTask) {
  SlurmOptions o;
  o.partition = "short";
  o.time_limit = "01:30:00";
  o.cpus_per_task = 2;
  o.sbatch_args = {"--mem=4G", "--account=lab"};
  const SlurmScripts s = BuildSlurmScripts(SweepJob("/data/out"), o, 3, {0, 2});
  EXPECT_EQ(s.array_spec, "0,2");
  for (const char* line :
       {"#SBATCH --job-name=vfgrasp-sweep-my_sweep\n", "#SBATCH --array=0,2\n",
        "#SBATCH --output=/data/out/slurm/logs/%x_%A_%a.out\n", "#SBATCH --cpus-per-task=2\n",
        "#SBATCH --partition=short\n", "#SBATCH --time=01:30:00\n", "#SBATCH --mem=4G\n",
        "#SBATCH --account=lab\n",
        "exec '/opt/vf grasp/vfgrasp' sweep /data/s.yaml --shard \"${SLURM_ARRAY_TASK_ID}/3\"\n"})
    EXPECT_NE(s.array_script.find(line), std::string::npos) << line << "\n" << s.array_script;
  for (const char* line : {"#SBATCH --job-name=vfgrasp-sweep-my_sweep-merge\n",
                           "#SBATCH --output=/data/out/slurm/logs/%x_%j.out\n",
                           "#SBATCH --mem=4G\n", "exec '/opt/vf grasp/vfgrasp' merge /data/out\n"})
    EXPECT_NE(s.merge_script.find(line), std::string::npos) << line << "\n" << s.merge_script;
  // Every #SBATCH line comes before the first command (sbatch stops reading at it).
  EXPECT_LT(s.array_script.rfind("#SBATCH"), s.array_script.find("\nexec "));
}

TEST(SlurmSubmit, BadOptionsAreRefusedNamingTheOption) {
  const auto refused = [](SlurmOptions o, const std::string& option, fs::path dir = "/data/out") {
    try {
      ValidateSlurmOptions(o, 7, dir);
      ADD_FAILURE() << option << " accepted";
    } catch (const vfg::Error& e) {
      EXPECT_NE(std::string(e.what()).find(option), std::string::npos) << e.what();
    }
  };
  SlurmOptions o;
  EXPECT_EQ(ValidateSlurmOptions(o, 7, "/data/out"), 7);  // one task per episode
  EXPECT_EQ(ValidateSlurmOptions(o, 500, "/data/out"), 64);
  o.tasks = 8;
  refused(o, "--tasks 8");
  o.tasks = 2;
  o.time_limit = "90 minutes";
  refused(o, "--time '90 minutes'");
  for (const char* ok : {"90", "1:30:00", "2-12", "2-12:30:00", "UNLIMITED"}) {
    o.time_limit = ok;
    EXPECT_NO_THROW(ValidateSlurmOptions(o, 7, "/data/out")) << ok;
  }
  o.partition = "a b";
  refused(o, "--partition 'a b'");
  o.partition.clear();
  o.sbatch_args = {"mem=4G"};
  refused(o, "--sbatch-arg 'mem=4G'");
  o.sbatch_args.clear();
  refused(o, "--out '/data/my out'", "/data/my out");
}

// Runs `script` with bash as array task `task` would run.
int RunAsTask(const fs::path& script, int task) {
  ::setenv("SLURM_ARRAY_TASK_ID", std::to_string(task).c_str(), 1);
  const ProcessResult r = RunProcess({"bash", script.string()});
  ::unsetenv("SLURM_ARRAY_TASK_ID");
  EXPECT_EQ(r.exit_code, 0) << script << " task " << task << ": " << r.err;
  return r.exit_code;
}

TEST(SlurmSubmit, DryRunWritesScriptsThatDoTheSweepWhenRunAsTheirTasks) {
  const fs::path dir = testing::FreshDir("slurm_dry_run");
  const fs::path sweep = testing::WriteSweep(dir, R"(
  - name: noise
    grid: {camera.realism.noise_sigma: [4], seed: [1, 2, 3]}
)",
                                             0.4);
  const fs::path out = dir / "out";
  const ProcessResult r = RunProcess({VFGRASP_EXECUTABLE, "sweep", sweep.string(), "--out",
                                      out.string(), "--slurm", "--tasks", "2", "--dry-run"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("not submitted (--dry-run)"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out / "slurm" / "jobs.json"));  // nothing was submitted
  const fs::path array = out / "slurm" / "array.sbatch", merge = out / "slurm" / "merge.sbatch";
  EXPECT_EQ(RunProcess({"bash", "-n", array.string()}).exit_code, 0);
  RunAsTask(array, 1);
  const ProcessResult partial = RunProcess({VFGRASP_EXECUTABLE, "status", out.string()});
  EXPECT_EQ(partial.exit_code, 1);
  EXPECT_NE(partial.out.find("3 episodes: 1 done, 0 failed, 2 missing"), std::string::npos)
      << partial.out;
  RunAsTask(array, 0);
  EXPECT_EQ(RunProcess({"bash", merge.string()}).exit_code, 0);
  EXPECT_EQ(RunProcess({VFGRASP_EXECUTABLE, "status", out.string()}).exit_code, 0);
  std::istringstream csv(testing::ReadFile(out / "results.csv"));
  int rows = -1;
  for (std::string line; std::getline(csv, line);) ++rows;
  EXPECT_EQ(rows, 3);
  fs::remove_all(dir);
}

TEST(SlurmSubmit, WithoutSbatchTheSubmissionFailsClearlyAndSubmitsNothing) {
  const fs::path dir = testing::FreshDir("slurm_no_sbatch");
  const fs::path sweep = testing::WriteSweep(dir, R"(
  - name: noise
    grid: {seed: [1, 2]}
)");
  const std::string path = std::getenv("PATH") ? std::getenv("PATH") : "";
  ::setenv("PATH", (dir / "empty").c_str(), 1);
  const ProcessResult r = RunProcess({VFGRASP_EXECUTABLE, "sweep", sweep.string(), "--out",
                                      (dir / "out").string(), "--slurm", "--tasks", "2"});
  ::setenv("PATH", path.c_str(), 1);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("sbatch not found on PATH"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out" / "slurm" / "jobs.json"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace vfg::app
