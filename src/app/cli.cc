#include "app/cli.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>

#include "core/error.h"
#include "core/mesh_import.h"

namespace vfg::app {

namespace {

// Why `text` cannot be used as an existing file (or folder), or "" if it can.
std::string PathProblem(const std::string& text, bool folder) {
  struct stat st = {};
  if (::stat(text.c_str(), &st) == 0) {
    if (folder == static_cast<bool>(S_ISDIR(st.st_mode))) return "";
    return fmt::format("'{}' is {}", text, folder ? "not a folder" : "a folder, not a file");
  }
  const int error = errno;
  char cwd[4096];
  if (error == ENOENT && !text.empty() && text[0] != '/' && ::getcwd(cwd, sizeof(cwd)) == nullptr)
    return fmt::format(
        "'{}' is relative, and the current folder was deleted or moved: change to an existing "
        "folder, or give an absolute path",
        text);
  if (error == ENOENT) return fmt::format("'{}' does not exist", text);
  if (error == ELOOP)
    return fmt::format("'{}' goes through a symbolic link that leads round in a loop", text);
  if (error == ENOTDIR)
    return fmt::format("'{}': a part of the path is a file, not a folder", text);
  return fmt::format("'{}' cannot be used: {}", text, std::strerror(error));
}

// Edits needed to turn `a` into `b` (Levenshtein distance).
std::size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

// "unknown subcommand 'runn' (did you mean 'run'?)" for the first word of `args` where a
// subcommand is expected that names none, or "" (CLI11 would only say one is required).
std::string UnknownSubcommand(CLI::App* app, const std::vector<std::string>& args) {
  CLI::App* at = app;
  for (const std::string& word : args) {
    if (!word.empty() && word[0] == '-') continue;  // --help, --version
    const std::vector<CLI::App*> subs = at->get_subcommands([](CLI::App*) { return true; });
    if (subs.empty()) return "";  // the positional arguments of a command
    CLI::App* next = nullptr;
    for (CLI::App* sub : subs)
      if (sub->get_name() == word) next = sub;
    if (next != nullptr) {
      at = next;
      continue;
    }
    std::string names, closest;
    std::size_t best = 3;  // suggest only a name within 2 edits
    for (CLI::App* sub : subs) {
      names += (names.empty() ? "" : ", ") + sub->get_name();
      if (const std::size_t d = EditDistance(word, sub->get_name()); d < best) {
        best = d;
        closest = sub->get_name();
      }
    }
    const std::string where = at == app ? "" : at->get_name() + " ";
    return fmt::format(
        "unknown subcommand '{}{}'{}; the subcommands are: {}", where, word,
        closest.empty() ? "" : fmt::format(" (did you mean '{}{}'?)", where, closest), names);
  }
  return "";
}

// A benchmark's --duration is at most a day.
constexpr double kMaxBenchSeconds = 86400.0;

}  // namespace

const CLI::Validator& ExistingFile() {
  static const CLI::Validator validator([](std::string& text) { return PathProblem(text, false); },
                                        "FILE");
  return validator;
}

const CLI::Validator& ExistingFolder() {
  static const CLI::Validator validator([](std::string& text) { return PathProblem(text, true); },
                                        "DIR");
  return validator;
}

namespace {

// Whether `input` is a finite number in (0, max]. (CLI::PositiveNumber refused 0 with its range
// printed as two 309-digit numbers, and let nan through.)
bool IsPositiveAtMost(const std::string& input, double max) {
  double value = 0.0;
  return CLI::detail::lexical_cast(input, value) && std::isfinite(value) && value > 0.0 &&
         value <= max;
}

}  // namespace

CLI::Validator PositiveFinite() {
  return CLI::Validator(
      [](std::string& input) -> std::string {
        if (IsPositiveAtMost(input, std::numeric_limits<double>::max())) return {};
        return "must be a finite number > 0, got '" + input + "'";
      },
      "X>0");
}

CLI::Validator LengthUnit() {
  return CLI::Validator(
      [](std::string& input) -> std::string {
        try {
          LengthUnitScale(input);
          return {};
        } catch (const Error& e) {
          return e.what();
        }
      },
      "UNIT");
}

CLI::Validator BenchSeconds() {
  return CLI::Validator(
      [](std::string& input) -> std::string {
        if (IsPositiveAtMost(input, kMaxBenchSeconds)) return {};
        return fmt::format("'{}' is not a duration: give simulated seconds > 0 and <= {}", input,
                           kMaxBenchSeconds);
      },
      fmt::format("SECONDS in (0, {}]", kMaxBenchSeconds));
}

void AddSlurmOptions(CLI::App* cmd, SlurmOptions* slurm) {
  CLI::Option* enabled = cmd->add_flag(
      "--slurm", slurm->enabled,
      "Submit as a Slurm job array (task i runs shard i/N into --out, a folder every node sees) "
      "and a merge job after it; again to resubmit the unfinished tasks");
  const auto needs_slurm = [&](CLI::Option* o) { o->needs(enabled); };
  needs_slurm(cmd->add_option("--tasks", slurm->tasks,
                              "Array tasks N (default: one per episode, at most 64)")
                  ->check(CLI::Range(1, 100000)));
  needs_slurm(cmd->add_option("--partition", slurm->partition, "Slurm partition"));
  needs_slurm(cmd->add_option("--time", slurm->time_limit,
                              "Time limit per task (HH:MM:SS or sbatch's other formats)"));
  needs_slurm(cmd->add_option("--cpus-per-task", slurm->cpus_per_task,
                              "CPUs per task; also each task's --workers")
                  ->check(CLI::Range(1, 64))
                  ->capture_default_str());
  needs_slurm(cmd->add_option("--sbatch-arg", slurm->sbatch_args,
                              "Extra sbatch option for both jobs, e.g. --sbatch-arg=--mem=4G "
                              "(repeatable)")
                  ->allow_extra_args(false));
  needs_slurm(cmd->add_flag("--dry-run", slurm->dry_run,
                            "Write the job scripts into --out/slurm/ and print the sbatch "
                            "commands, submit nothing"));
}

int ParseAndRun(CLI::App& app, const CommandRun& chosen, int argc, char** argv) {
  if (const std::string unknown =
          UnknownSubcommand(&app, std::vector<std::string>(argv + 1, argv + argc));
      !unknown.empty()) {
    std::fprintf(stderr, "error: %s\nRun with --help for the subcommands and options.\n",
                 unknown.c_str());
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    std::fprintf(stderr, "error: %s\nRun with --help for the subcommands and options.\n", e.what());
    return 2;
  }
  spdlog::set_pattern("[%l] %v");
  try {
    return chosen ? chosen() : 0;
  } catch (const vfg::Error& e) {  // vfg::ConfigError too
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const std::filesystem::filesystem_error& e) {
    // A folder or file the system refused (its message names the path and the reason).
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "internal error: %s\n", e.what());
    return 2;
  }
}

}  // namespace vfg::app
