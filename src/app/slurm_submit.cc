#include "app/slurm_submit.h"

#include <fmt/format.h>
#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>

#include "app/subprocess.h"
#include "core/error.h"
#include "core/files.h"
#include "core/path_name.h"
#include "run/version.h"

namespace vfg::app {

namespace fs = std::filesystem;

namespace {

constexpr int kDefaultMaxTasks = 64;

// `text` as one word of a bash command line: as it is if it holds only characters no shell
// reads specially, else in single quotes (inside which bash reads nothing specially), each
// single quote of `text` written as '\'' (end the quotes, an escaped quote, quote again).
std::string ShellQuote(const std::string& text) {
  if (!text.empty() && text.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                              "0123456789_-./=:,+@") == std::string::npos)
    return text;
  std::string quoted = "'";
  for (char c : text) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

// A job name Slurm and file systems take: letters, digits, '_', '-', '.'.
std::string JobName(const ArrayJob& job) {
  std::string name = fmt::format("vfgrasp-{}-{}", job.kind, job.name);
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-' && c != '.') c = '_';
  return name;
}

std::string CommandLine(const std::vector<std::string>& argv, int task_count) {
  std::string line;
  for (const std::string& a : argv) {
    if (!line.empty()) line += ' ';
    line += a == kShardArgument ? fmt::format("\"${{SLURM_ARRAY_TASK_ID}}/{}\"", task_count)
                                : ShellQuote(a);
  }
  return line;
}

// The #SBATCH lines both scripts share.
std::string CommonDirectives(const SlurmOptions& o) {
  std::string lines;
  if (!o.partition.empty()) lines += fmt::format("#SBATCH --partition={}\n", o.partition);
  if (!o.time_limit.empty()) lines += fmt::format("#SBATCH --time={}\n", o.time_limit);
  for (const std::string& a : o.sbatch_args) lines += fmt::format("#SBATCH {}\n", a);
  return lines;
}

fs::path SlurmDir(const ArrayJob& job) { return job.dir / "slurm"; }

// Refuses a value with a control character: a newline or CR in a job script would end its line
// (even inside quotes, a comment or an #SBATCH line) and start another.
void CheckOneLine(const std::string& what, const std::string& value) {
  if (HasControlCharacter(value))
    throw Error(
        fmt::format("{} '{}' holds a control character (newline, CR, tab, ...): it cannot "
                    "go into a job script",
                    what, Printable(value)));
}

// An --sbatch-arg is one option as sbatch reads it from an #SBATCH line: a dash, a letter, then
// letters, digits, '-' or '_', and a value after '=' (or attached to a one-letter option) with
// no space, quote or backslash, so that sbatch reads it as exactly one word, unchanged.
void CheckSbatchArg(const std::string& a) {
  CheckOneLine("--sbatch-arg", a);
  static const std::regex kOption(
      R"((--[A-Za-z][A-Za-z0-9_-]*(=[^\s'"\\]+)?)|(-[A-Za-z][^\s'"\\]*))");
  if (!std::regex_match(a, kOption))
    throw Error(fmt::format(
        "--sbatch-arg '{}': expected one sbatch option such as --mem=4G (one word: no spaces, "
        "quotes or backslashes; give each option its own --sbatch-arg)",
        a));
  const std::string name = a.substr(0, a.find('='));
  if (name == "--wrap" || name == "--array" || a.rfind("-a", 0) == 0)
    throw Error(
        fmt::format("--sbatch-arg '{}': vfgrasp writes the job's command and its array", a));
}

// Every value the options put into the scripts' #SBATCH lines.
void CheckOptionValues(const SlurmOptions& o) {
  CheckOneLine("--partition", o.partition);
  CheckOneLine("--time", o.time_limit);
  if (o.cpus_per_task < 1 || o.cpus_per_task > 64)
    throw Error(fmt::format("--cpus-per-task {}: must be in [1, 64]", o.cpus_per_task));
  if (!o.partition.empty() && !std::regex_match(o.partition, std::regex("[A-Za-z0-9_.,-]+")))
    throw Error(fmt::format("--partition '{}': not a partition name", Printable(o.partition)));
  if (!o.time_limit.empty() &&
      !std::regex_match(o.time_limit, std::regex(R"((\d+-)?\d+(:\d+){0,2}|UNLIMITED|INFINITE)")))
    throw Error(
        fmt::format("--time '{}': expected minutes, MM:SS, HH:MM:SS, D-HH, D-HH:MM or D-HH:MM:SS",
                    Printable(o.time_limit)));
  for (const std::string& a : o.sbatch_args) CheckSbatchArg(a);
}

// The output folder goes unquoted into the #SBATCH --output lines (sbatch splits them at spaces,
// reads quotes and backslashes, and expands '%').
void CheckOutputFolder(const fs::path& dir) {
  CheckOneLine("--out", dir.string());
  if (dir.string().find_first_of(" '\"\\%") != std::string::npos)
    throw Error(fmt::format(
        "--out '{}': Slurm's #SBATCH lines take no spaces, quotes, backslashes or '%' in paths",
        dir.string()));
}

// Every value of `job` and `o` that the scripts hold (throws vfg::Error naming it).
void CheckScriptValues(const ArrayJob& job, const SlurmOptions& o) {
  CheckOptionValues(o);
  CheckOutputFolder(job.dir);
  CheckOneLine(fmt::format("the {}'s kind", job.kind), job.kind);
  CheckOneLine(fmt::format("the {}'s name", job.kind), job.name);
  for (const auto* command : {&job.task_command, &job.merge_command})
    for (const std::string& a : *command) CheckOneLine("the job's command argument", a);
}

// This process's command line, runnable from anywhere: "cd DIR && /abs/vfgrasp ARGS...".
std::string ThisCommandLine() {
  std::string cmdline;
  try {
    cmdline = ReadFileBytes("/proc/self/cmdline");
  } catch (const Error&) {
    return "";
  }
  std::vector<std::string> argv;
  std::string arg;
  for (char c : cmdline) {
    if (c == '\0') {
      argv.push_back(arg);
      arg.clear();
    } else {
      arg += c;
    }
  }
  if (argv.empty()) return "";
  argv.front() = fs::read_symlink("/proc/self/exe").string();
  std::string line = "cd ";
  line += ShellQuote(fs::current_path().string());
  line += " &&";
  for (const std::string& a : argv) {
    line += ' ';
    line += ShellQuote(a);
  }
  return line;
}

std::string UtcNow() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char text[32];
  std::strftime(text, sizeof(text), "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

nlohmann::json ReadJobs(const fs::path& file) {
  if (!fs::exists(file)) return {{"submissions", nlohmann::json::array()}};
  try {
    return nlohmann::json::parse(ReadFileBytes(file));
  } catch (const nlohmann::json::exception& e) {
    throw Error(fmt::format("{}: not valid JSON: {}", file.string(), e.what()));
  }
}

fs::path JobsFile(const fs::path& dir) { return dir / "slurm" / "jobs.json"; }

// Submits `script` with sbatch; returns the job id.
std::string Sbatch(const std::vector<std::string>& options, const fs::path& script) {
  std::vector<std::string> argv = {"sbatch", "--parsable"};
  argv.insert(argv.end(), options.begin(), options.end());
  argv.push_back(script.string());
  const ProcessResult r = RunProcess(argv);
  if (!r.started)
    throw Error(
        "sbatch not found on PATH: --slurm needs Slurm's client commands (Debian: "
        "slurm-client), or use --dry-run to write the job scripts only");
  std::string id = r.out.substr(0, r.out.find_first_of(";\n"));
  if (r.exit_code != 0 || id.empty() || id.find_first_not_of("0123456789") != std::string::npos)
    throw Error(fmt::format("sbatch {} failed (exit {}): {}{}", script.string(), r.exit_code, r.err,
                            r.out));
  return id;
}

}  // namespace

std::vector<SlurmSubmission> ReadSubmissions(const fs::path& dir) {
  std::vector<SlurmSubmission> out;
  const fs::path file = JobsFile(dir);
  const nlohmann::json jobs = ReadJobs(file);
  try {
    for (const auto& j : jobs.at("submissions"))
      out.push_back({j.at("array_job").get<std::string>(), j.at("merge_job").get<std::string>(),
                     j.at("task_count").get<int>(), j.at("tasks").get<std::vector<int>>(),
                     j.value("command", std::string())});
  } catch (const nlohmann::json::exception& e) {
    throw Error(fmt::format("{}: {}", file.string(), e.what()));
  }
  return out;
}

std::vector<std::string> ActiveJobs(const std::vector<SlurmSubmission>& submissions) {
  std::set<std::string> ours;
  for (const SlurmSubmission& s : submissions) ours.insert({s.array_job, s.merge_job});
  if (ours.empty()) return {};
  // %F: the array's job id for array tasks, the job id otherwise.
  const ProcessResult q = RunProcess({"squeue", "--noheader", "--format=%F"});
  if (!q.started) throw Error("squeue not found on PATH (Slurm's client commands)");
  if (q.exit_code != 0) throw Error(fmt::format("squeue failed (exit {}): {}", q.exit_code, q.err));
  std::set<std::string> active;
  std::istringstream lines(q.out);
  for (std::string id; lines >> id;)
    if (ours.count(id)) active.insert(id);
  return {active.begin(), active.end()};
}

ArrayJob ShardedArrayJob(const std::string& kind, const std::string& name, const fs::path& file,
                         const fs::path& dir, const SlurmOptions& options) {
  ArrayJob job;
  job.kind = kind;
  job.name = name;
  job.dir = dir;
  const std::string exe = fs::read_symlink("/proc/self/exe").string();
  job.task_command = {exe,
                      kind,
                      fs::absolute(file).lexically_normal().string(),
                      "--out",
                      dir.string(),
                      "--shard",
                      kShardArgument,
                      "--workers",
                      std::to_string(options.cpus_per_task),
                      "--quiet"};
  job.merge_command = {exe, "merge", dir.string()};
  return job;
}

int ValidateSlurmOptions(const SlurmOptions& o, int episodes, const fs::path& dir) {
  if (episodes < 1) throw Error("--slurm: the list has no episodes");
  const int tasks = o.tasks.value_or(std::min(episodes, kDefaultMaxTasks));
  if (tasks < 1) throw Error(fmt::format("--tasks {}: must be at least 1", tasks));
  if (tasks > episodes)
    throw Error(fmt::format("--tasks {}: more tasks than the {} episodes", tasks, episodes));
  CheckOptionValues(o);
  CheckOutputFolder(dir);
  return tasks;
}

int ValidateSlurmJob(const ArrayJob& job, const SlurmOptions& options) {
  const int tasks = ValidateSlurmOptions(options, job.episodes, job.dir);
  CheckScriptValues(job, options);
  return tasks;
}

std::vector<int> UnfinishedTasks(const ArrayJob& job, int task_count) {
  std::set<int> tasks;
  for (int e = 0; e < job.episodes; ++e)
    if (!job.finished(e)) tasks.insert(e % task_count);
  return {tasks.begin(), tasks.end()};
}

std::string ArraySpec(const std::vector<int>& tasks) {
  std::string spec;
  for (std::size_t i = 0; i < tasks.size();) {
    std::size_t j = i;
    while (j + 1 < tasks.size() && tasks[j + 1] == tasks[j] + 1) ++j;
    if (!spec.empty()) spec += ',';
    spec += j == i ? fmt::format("{}", tasks[i]) : fmt::format("{}-{}", tasks[i], tasks[j]);
    i = j + 1;
  }
  return spec;
}

SlurmScripts BuildSlurmScripts(const ArrayJob& job, const SlurmOptions& o, int task_count,
                               const std::vector<int>& tasks) {
  CheckScriptValues(job, o);
  SlurmScripts s;
  s.array_spec = ArraySpec(tasks);
  const std::string name = JobName(job);
  const fs::path logs = SlurmDir(job) / "logs";
  s.array_script = fmt::format(
      "#!/bin/bash\n"
      "# vfgrasp {kind} '{title}' as a Slurm job array: task i runs shard i/{n} of its episodes\n"
      "# into {dir} (written by vfgrasp {version}). Submitting the same vfgrasp command again\n"
      "# submits only the tasks that own unfinished episodes.\n"
      "#SBATCH --job-name={name}\n"
      "#SBATCH --array={spec}\n"
      "#SBATCH --output={logs}/%x_%A_%a.out\n"
      "#SBATCH --cpus-per-task={cpus}\n"
      "{common}"
      "exec {command}\n",
      fmt::arg("kind", job.kind), fmt::arg("title", job.name), fmt::arg("n", task_count),
      fmt::arg("dir", job.dir.string()), fmt::arg("version", run::VersionString()),
      fmt::arg("name", name), fmt::arg("spec", s.array_spec), fmt::arg("logs", logs.string()),
      fmt::arg("cpus", o.cpus_per_task), fmt::arg("common", CommonDirectives(o)),
      fmt::arg("command", CommandLine(job.task_command, task_count)));
  s.merge_script = fmt::format(
      "#!/bin/bash\n"
      "# Joins what the array tasks of vfgrasp {kind} '{title}' left in {dir}; submitted to run\n"
      "# after the array however its tasks end (--dependency=afterany).\n"
      "#SBATCH --job-name={name}-merge\n"
      "#SBATCH --output={logs}/%x_%j.out\n"
      "#SBATCH --cpus-per-task=1\n"
      "{common}"
      "exec {command}\n",
      fmt::arg("kind", job.kind), fmt::arg("title", job.name), fmt::arg("dir", job.dir.string()),
      fmt::arg("name", name), fmt::arg("logs", logs.string()),
      fmt::arg("common", CommonDirectives(o)),
      fmt::arg("command", CommandLine(job.merge_command, task_count)));
  return s;
}

int SubmitArray(const ArrayJob& job, const SlurmOptions& o) {
  const int task_count = ValidateSlurmJob(job, o);
  const std::vector<int> tasks = UnfinishedTasks(job, task_count);
  if (tasks.empty()) {
    fmt::print("{} '{}': all {} episodes in {} are finished; nothing to submit ({})\n", job.kind,
               job.name, job.episodes, job.dir.string(),
               fmt::format("vfgrasp merge {} writes the results", job.dir.string()));
    return 0;
  }
  const fs::path slurm = SlurmDir(job);
  fs::create_directories(slurm / "logs");
  const fs::path jobs_file = JobsFile(job.dir);
  nlohmann::json jobs = ReadJobs(jobs_file);
  if (!o.dry_run)
    if (const std::vector<std::string> active = ActiveJobs(ReadSubmissions(job.dir));
        !active.empty())
      throw Error(fmt::format(
          "jobs {} of an earlier submission into {} are still queued or running: wait for them "
          "(squeue -j {}) or cancel them (scancel), then submit again",
          fmt::join(active, ", "), job.dir.string(), fmt::join(active, ",")));

  const SlurmScripts s = BuildSlurmScripts(job, o, task_count, tasks);
  const fs::path array_file = slurm / "array.sbatch", merge_file = slurm / "merge.sbatch";
  WriteFileAtomically(array_file, s.array_script);
  WriteFileAtomically(merge_file, s.merge_script);
  for (const fs::path& f : {array_file, merge_file}) ::chmod(f.c_str(), 0755);
  const std::string tasks_text =
      fmt::format("task{} {} of {}", tasks.size() == 1 ? "" : "s", s.array_spec, task_count);
  if (o.dry_run) {
    fmt::print(
        "wrote {} ({}) and {}; not submitted (--dry-run). To submit:\n"
        "  id=$(sbatch --parsable {})\n"
        "  sbatch --dependency=afterany:$id {}\n",
        array_file.string(), tasks_text, merge_file.string(), array_file.string(),
        merge_file.string());
    return 0;
  }
  const std::string array_id = Sbatch({}, array_file);
  const std::string merge_id = Sbatch({"--dependency=afterany:" + array_id}, merge_file);
  jobs.at("submissions")
      .push_back({{"array_job", array_id},
                  {"merge_job", merge_id},
                  {"task_count", task_count},
                  {"tasks", tasks},
                  {"submitted_utc", UtcNow()},
                  {"command", ThisCommandLine()}});
  WriteFileAtomically(jobs_file, jobs.dump(2) + "\n");
  fmt::print(
      "submitted array job {} ({}, {} CPU{} each) and merge job {} (after the array ends)\n"
      "  follow: squeue -j {},{}   or   vfgrasp status {}\n"
      "  logs:   {}\n"
      "  resume: run this command again; it submits only the tasks with unfinished episodes\n",
      array_id, tasks_text, o.cpus_per_task, o.cpus_per_task == 1 ? "" : "s", merge_id, array_id,
      merge_id, job.dir.string(), (slurm / "logs").string());
  return 0;
}

}  // namespace vfg::app
