// The Slurm submission without a cluster: array lists, the job scripts' lines, bad options
// refused with the option named, and a --dry-run whose scripts, run by bash with the variables
// Slurm would set, do the sweep (the live cluster is in tests/cluster).

#include "app/slurm_submit.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <map>
#include <sstream>

#include "app/subprocess.h"
#include "core/error.h"
#include "core/path_name.h"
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

// ---------------------------------------------------------------------------------------------
// No value can add a line or a command to a job script: each value of a fuzz list, put into one
// place of the scripts at a time (the name, the output folder, the binary's and the sweep file's
// paths, --partition, --time, --sbatch-arg), is refused with the place named, or the scripts
// pass `bash -n`, have the lines of the plain scripts (one word after each #SBATCH), and, run by
// bash, start the binary with exactly the arguments of the job, nothing else run.

// Values that a shell or sbatch reads specially.
const std::vector<std::string>& FuzzValues() {
  static const std::vector<std::string> values = {"plain",
                                                  "x\nexec touch PWNED #",
                                                  "a\rb",
                                                  "a\tb",
                                                  "\n",
                                                  "a;touch PWNED",
                                                  "$(touch PWNED)",
                                                  "`touch PWNED`",
                                                  "a'b",
                                                  "'",
                                                  "a\"b",
                                                  "\"$(touch PWNED)\"",
                                                  "a\\b",
                                                  "a b",
                                                  "$HOME",
                                                  "a&&touch PWNED",
                                                  "a|touch PWNED",
                                                  "#x",
                                                  "%x",
                                                  "*",
                                                  "a\177b",
                                                  "a'$(touch PWNED)'b",
                                                  "!x",
                                                  "a>PWNED",
                                                  "-x"};
  return values;
}

enum class Slot { kName, kOut, kBinary, kSweepFile, kPartition, kTime, kSbatchArg };
const std::pair<Slot, const char*> kSlots[] = {
    {Slot::kName, "name"},           {Slot::kOut, "out"},
    {Slot::kBinary, "binary"},       {Slot::kSweepFile, "sweep file"},
    {Slot::kPartition, "partition"}, {Slot::kTime, "time"},
    {Slot::kSbatchArg, "sbatch-arg"}};

struct FuzzedJob {
  ArrayJob job;
  SlurmOptions options;
};

// The job of a 3-task sweep array with `value` in `slot`. The binary is a script under `root`
// that writes its arguments to $ARGV_FILE.
FuzzedJob Fuzzed(Slot slot, const std::string& value, const fs::path& root) {
  FuzzedJob f;
  fs::path exe = root / "bin" / "printargs";
  fs::path sweep = root / "sweeps" / "s.yaml";
  fs::path out = root / "out";
  std::string name = "my sweep";
  if (slot == Slot::kName) name = value;
  if (slot == Slot::kOut) out = root / ("out" + value);
  if (slot == Slot::kBinary) exe = root / ("bin" + value) / "printargs";
  if (slot == Slot::kSweepFile) sweep = root / ("sweeps" + value) / "s.yaml";
  f.options.time_limit = "10";
  f.options.sbatch_args = {"--mem=4G"};
  if (slot == Slot::kPartition) f.options.partition = value;
  if (slot == Slot::kTime) f.options.time_limit = value;
  if (slot == Slot::kSbatchArg) f.options.sbatch_args = {"--comment=" + value};
  f.job.kind = "sweep";
  f.job.name = name;
  f.job.dir = out;
  f.job.task_command = {exe.string(), "sweep",   sweep.string(), "--out",
                        out.string(), "--shard", kShardArgument, "--quiet"};
  f.job.merge_command = {exe.string(), "merge", out.string()};
  f.job.episodes = 3;
  f.job.finished = [](int) { return false; };
  return f;
}

// What each line of a script is: "#!", "#", "#SBATCH --OPTION" or "exec".
std::vector<std::string> LineShapes(const std::string& script) {
  std::vector<std::string> shapes;
  std::istringstream lines(script);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("#SBATCH ", 0) == 0)
      shapes.push_back(line.substr(0, line.find_first_of("= ", 8)));
    else if (line.rfind("#!", 0) == 0 || line.rfind("# ", 0) == 0)
      shapes.push_back(line.substr(0, 2));
    else
      shapes.push_back(line.substr(0, line.find(' ')));
  }
  return shapes;
}

// The NUL-separated words of `text`.
std::vector<std::string> Words(const std::string& text) {
  std::vector<std::string> words;
  std::string word;
  for (char c : text) {
    if (c == '\0') {
      words.push_back(word);
      word.clear();
    } else {
      word += c;
    }
  }
  return words;
}

// Runs `script` with bash in `cwd` as array task 1; returns the arguments the binary got.
std::vector<std::string> ArgumentsWhenRun(const fs::path& script, const fs::path& cwd) {
  const fs::path argv_file = cwd / "argv";
  fs::remove(argv_file);
  const ProcessResult r =
      RunProcess({"env", "SLURM_ARRAY_TASK_ID=1", "ARGV_FILE=" + argv_file.string(), "bash", "-c",
                  "cd \"$1\" && exec bash \"$2\"", "bash", cwd.string(), script.string()});
  EXPECT_EQ(r.exit_code, 0) << script << ": " << r.err;
  return Words(testing::ReadFile(argv_file));
}

TEST(SlurmSubmit, NoValueCanAddALineOrACommandToTheJobScripts) {
  const fs::path root = testing::FreshDir("slurm_fuzz");
  const fs::path cwd = root / "cwd";
  fs::create_directories(cwd);
  int accepted = 0, refused = 0;
  for (const auto& [slot, slot_name] : kSlots) {
    const FuzzedJob plain = Fuzzed(slot, slot == Slot::kTime ? "10" : "plain", root);
    const SlurmScripts baseline = BuildSlurmScripts(plain.job, plain.options, 3, {0, 1, 2});
    for (const std::string& value : FuzzValues()) {
      const std::string what = std::string(slot_name) + " '" + Printable(value) + "'";
      const FuzzedJob f = Fuzzed(slot, value, root);
      SlurmScripts s;
      try {
        ValidateSlurmJob(f.job, f.options);
        s = BuildSlurmScripts(f.job, f.options, 3, {0, 1, 2});
      } catch (const vfg::Error& e) {
        ++refused;
        const std::string message = e.what();
        EXPECT_FALSE(HasControlCharacter(message)) << what << ": " << Printable(message);
        if (HasControlCharacter(value)) {
          EXPECT_NE(message.find("control character"), std::string::npos)
              << what << ": " << message;
        }
        const std::map<Slot, std::string> option = {{Slot::kOut, "--out"},
                                                    {Slot::kPartition, "--partition"},
                                                    {Slot::kTime, "--time"},
                                                    {Slot::kSbatchArg, "--sbatch-arg"}};
        if (option.count(slot)) {
          EXPECT_NE(message.find(option.at(slot)), std::string::npos) << what << ": " << message;
        }
        continue;
      }
      ++accepted;
      EXPECT_FALSE(HasControlCharacter(value)) << what << " accepted";
      // The lines of the plain scripts, one word after each #SBATCH.
      for (const auto& [script, plain_script] :
           {std::pair{s.array_script, baseline.array_script},
            std::pair{s.merge_script, baseline.merge_script}}) {
        EXPECT_EQ(LineShapes(script), LineShapes(plain_script)) << what << "\n" << script;
        std::istringstream lines(script);
        for (std::string line; std::getline(lines, line);)
          if (line.rfind("#SBATCH ", 0) == 0) {
            EXPECT_EQ(line.find_first_of(" \t", 8), std::string::npos) << what << ": " << line;
          }
      }
      // Written, checked by bash, and run: the binary gets exactly the job's arguments.
      const fs::path exe = f.job.task_command.front();
      fs::create_directories(exe.parent_path());
      testing::WriteFile(exe, "#!/bin/bash\nprintf '%s\\0' \"$@\" > \"$ARGV_FILE\"\n");
      fs::permissions(exe, fs::perms::owner_all);
      const fs::path array = root / "array.sbatch", merge = root / "merge.sbatch";
      testing::WriteFile(array, s.array_script);
      testing::WriteFile(merge, s.merge_script);
      for (const fs::path& script : {array, merge})
        EXPECT_EQ(RunProcess({"bash", "-n", script.string()}).exit_code, 0) << what;
      std::vector<std::string> task(f.job.task_command.begin() + 1, f.job.task_command.end());
      for (std::string& a : task)
        if (a == kShardArgument) a = "1/3";
      EXPECT_EQ(ArgumentsWhenRun(array, cwd), task) << what << "\n" << s.array_script;
      EXPECT_EQ(
          ArgumentsWhenRun(merge, cwd),
          std::vector<std::string>(f.job.merge_command.begin() + 1, f.job.merge_command.end()))
          << what << "\n"
          << s.merge_script;
      fs::remove(exe);
      // Nothing else ran: the folder holds only what the scripts' binary wrote.
      for (const auto& entry : fs::directory_iterator(cwd))
        EXPECT_EQ(entry.path().filename().string(), "argv") << what;
    }
  }
  std::printf("[  FUZZ    ] %d values accepted and checked, %d refused\n", accepted, refused);
  EXPECT_GT(accepted, 40);
  EXPECT_GT(refused, 20);
  fs::remove_all(root);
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
