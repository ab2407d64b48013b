#pragma once
// `--slurm`: a sweep or a dataset as a Slurm job array and a merge job that runs after it
// (dependency afterany), both written into DIR/slurm/ and submitted with sbatch. Array task i
// runs shard i/N into the shared folder DIR (every node must see DIR, the binary and the source
// tree at the same paths); the merge job joins what the tasks left there. Submitting again
// submits only the tasks that own unfinished episodes, and is refused while jobs of an earlier
// submission into DIR are still queued or running (two tasks would run the same episodes).
//
//   DIR/slurm/array.sbatch, merge.sbatch   the job scripts (rewritten at each submission)
//   DIR/slurm/logs/                        one log per array task and per merge job
//   DIR/slurm/jobs.json                    every submission: job ids, tasks, the command

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace vfg::app {

struct SlurmOptions {
  bool enabled = false;
  std::optional<int> tasks;              ///< array size N (default: min(episodes, 64))
  std::string partition;                 ///< empty: the cluster's default
  std::string time_limit;                ///< per task, in a format sbatch --time takes
  int cpus_per_task = 1;                 ///< also each task's --workers
  std::vector<std::string> sbatch_args;  ///< extra `#SBATCH` lines, e.g. --mem=4G
  bool dry_run = false;                  ///< write the scripts, print the sbatch commands
};

/// The argument of a task command that becomes "${SLURM_ARRAY_TASK_ID}/N" in the script.
inline constexpr const char* kShardArgument = "{shard}";

struct ArrayJob {
  std::string kind;  ///< "sweep" or "dataset"
  std::string name;  ///< the sweep's or dataset's name
  std::filesystem::path dir;
  std::vector<std::string> task_command;   ///< argv of one task, with kShardArgument
  std::vector<std::string> merge_command;  ///< argv of the merge job
  int episodes = 0;
  std::function<bool(int episode)> finished;
};

/// The job of `vfgrasp KIND FILE --out DIR` as an array: each task runs `vfgrasp KIND FILE --out
/// DIR --shard {shard} --workers C --quiet` (C = --cpus-per-task), the merge `vfgrasp merge DIR`.
/// The caller adds its own task arguments, `episodes` and `finished`.
ArrayJob ShardedArrayJob(const std::string& kind, const std::string& name,
                         const std::filesystem::path& file, const std::filesystem::path& dir,
                         const SlurmOptions& options);

struct SlurmScripts {
  std::string array_spec;  ///< sbatch --array, e.g. "0-3" or "1,5"
  std::string array_script, merge_script;
};

/// Checks the options (throws vfg::Error naming the option) and returns the array size. Every
/// value that goes into a job script is one line: no control characters; an --sbatch-arg is one
/// word that sbatch reads unchanged; the output folder has no spaces, quotes, backslashes or '%'.
int ValidateSlurmOptions(const SlurmOptions& options, int episodes,
                         const std::filesystem::path& dir);
/// The same, and every value of `job` the scripts hold (its name, paths and command arguments),
/// before anything is written. Returns the array size.
int ValidateSlurmJob(const ArrayJob& job, const SlurmOptions& options);

/// The tasks of an N-task array that own an unfinished episode.
std::vector<int> UnfinishedTasks(const ArrayJob& job, int task_count);

/// "0-3", "1,3,5-7": Slurm's --array list of `tasks` (sorted, distinct).
std::string ArraySpec(const std::vector<int>& tasks);

/// The two job scripts for `tasks` of an array of `task_count`: every command argument quoted
/// for bash, every other value checked as ValidateSlurmJob does (throws vfg::Error naming it).
SlurmScripts BuildSlurmScripts(const ArrayJob& job, const SlurmOptions& options, int task_count,
                               const std::vector<int>& tasks);

/// One earlier submission into a folder, from DIR/slurm/jobs.json.
struct SlurmSubmission {
  std::string array_job, merge_job;
  int task_count = 0;
  std::vector<int> tasks;
  std::string command;  ///< the vfgrasp command line that submitted it
};
/// Every submission recorded in DIR/slurm/jobs.json (none if there is no such file).
std::vector<SlurmSubmission> ReadSubmissions(const std::filesystem::path& dir);
/// The job ids among `submissions` that Slurm still has queued or running (asks squeue; throws
/// vfg::Error if it cannot).
std::vector<std::string> ActiveJobs(const std::vector<SlurmSubmission>& submissions);

/// Writes the scripts and submits them (or prints the commands with --dry-run). Returns 0.
int SubmitArray(const ArrayJob& job, const SlurmOptions& options);

}  // namespace vfg::app
