#include "app/status_command.h"

#include <fmt/format.h>

#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "app/cli.h"
#include "app/slurm_submit.h"
#include "core/enum_names.h"
#include "core/error.h"
#include "core/files.h"
#include "cosim/episode.h"
#include "dataset/dataset_folder.h"

namespace vfg::app {

namespace fs = std::filesystem;

namespace {

// Positions in the folder's episode list, by state.
struct ListState {
  std::string title;
  int episodes = 0;
  std::vector<int> done, failed, missing;
  std::vector<std::string> unreadable;  ///< "FILE: why" of results that cannot be read
};

nlohmann::json ReadJson(const fs::path& file) {
  try {
    return nlohmann::json::parse(ReadFileBytes(file));
  } catch (const nlohmann::json::exception& e) {
    throw Error(fmt::format("{}: not valid JSON: {}", file.string(), e.what()));
  }
}

// The run status an episode's summary.json records; one it does not name is no result.
cosim::RunStatus RecordedStatus(const fs::path& summary) {
  const std::string name = ReadJson(summary).at("status").get<std::string>();
  const std::optional<cosim::RunStatus> status = ParseEnum<cosim::RunStatus>(name);
  if (!status)
    throw Error(fmt::format("{}: key 'status' must be one of {}, got '{}'", summary.string(),
                            EnumNameList<cosim::RunStatus>(), name));
  return *status;
}

// A sweep folder: the ids of sweep.json against each episode folder's params.json.
ListState SweepState(const fs::path& dir) {
  const nlohmann::json manifest = ReadJson(dir / "sweep.json");
  std::map<std::string, bool> finished;  // id -> ended in "error"
  std::vector<std::string> unreadable;
  if (fs::is_directory(dir / "episodes"))
    for (const auto& entry : fs::directory_iterator(dir / "episodes")) {
      const fs::path params = entry.path() / "params.json", summary = entry.path() / "summary.json";
      if (entry.path().filename().string()[0] == '.' || !fs::is_regular_file(params) ||
          !fs::is_regular_file(summary))
        continue;
      // An unreadable episode is no result: counted as missing, and named.
      try {
        const std::string id = ReadJson(params).at("id").get<std::string>();
        finished[id] = RecordedStatus(summary) == cosim::RunStatus::kError;
      } catch (const Error& e) {
        unreadable.push_back(e.what());
      } catch (const std::exception& e) {
        unreadable.push_back(fmt::format("{}: {}", entry.path().string(), e.what()));
      }
    }
  ListState s;
  s.unreadable = unreadable;
  s.title = fmt::format("sweep '{}'", manifest.value("name", std::string()));
  const nlohmann::json& ids = manifest.at("episodes");
  s.episodes = static_cast<int>(ids.size());
  for (int p = 0; p < s.episodes; ++p) {
    const auto it = finished.find(ids[static_cast<std::size_t>(p)].get<std::string>());
    (it == finished.end() ? s.missing : it->second ? s.failed : s.done).push_back(p);
  }
  return s;
}

ListState DatasetState(const fs::path& dir) {
  const dataset::DatasetFolderState d = dataset::ReadDatasetFolder(dir);
  ListState s;
  std::string statuses;
  for (const auto& [name, count] : d.statuses)
    statuses += fmt::format("{}{} {}", statuses.empty() ? "" : ", ", count, name);
  s.title = fmt::format("dataset '{}'{}{}", d.plan.manifest_head.value("name", std::string()),
                        d.complete ? " (complete: manifest written)" : "",
                        statuses.empty() ? "" : " — episodes " + statuses);
  s.episodes = d.plan.episodes;
  s.done = d.committed;
  s.missing = d.missing;
  return s;
}

std::string List(const std::vector<int>& positions) {
  std::string text = ArraySpec(positions);
  return text.size() > 200 ? text.substr(0, 200) + "..." : text;
}

void PrintSlurm(const fs::path& dir, const ListState& s) {
  const std::vector<SlurmSubmission> submissions = ReadSubmissions(dir);
  if (submissions.empty()) return;
  const SlurmSubmission& last = submissions.back();
  fmt::print("  Slurm: {} submission{}; last: array job {} (tasks {} of {}), merge job {}\n",
             submissions.size(), submissions.size() == 1 ? "" : "s", last.array_job,
             ArraySpec(last.tasks), last.task_count, last.merge_job);
  try {
    const std::vector<std::string> active = ActiveJobs(submissions);
    fmt::print("  queued or running: {}\n",
               active.empty() ? "none" : fmt::format("jobs {}", fmt::join(active, ", ")));
  } catch (const Error& e) {
    const std::string why = e.what();
    fmt::print("  queued or running: unknown ({})\n", why.substr(0, why.find('\n')));
  }
  std::set<int> tasks;
  for (int p : s.failed) tasks.insert(p % last.task_count);
  for (int p : s.missing) tasks.insert(p % last.task_count);
  if (!tasks.empty())
    fmt::print("  to resubmit (tasks {} of {}): {}\n", ArraySpec({tasks.begin(), tasks.end()}),
               last.task_count, last.command);
}

}  // namespace

int StatusCommand(const StatusOptions& options) {
  const fs::path& dir = options.dir;
  ListState s;
  if (fs::is_regular_file(dir / "sweep.json"))
    s = SweepState(dir);
  else if (dataset::IsDatasetFolder(dir))
    s = DatasetState(dir);
  else
    throw Error(
        fmt::format("{}: neither a sweep folder (sweep.json) nor a dataset folder ({} "
                    "or {})",
                    dir.string(), dataset::kManifestFile, dataset::kPlanFile));
  fmt::print("{} in {}\n  {} episodes: {} done, {} failed, {} missing\n", s.title, dir.string(),
             s.episodes, s.done.size(), s.failed.size(), s.missing.size());
  if (!s.failed.empty()) fmt::print("  failed (list positions): {}\n", List(s.failed));
  if (!s.missing.empty()) fmt::print("  missing (list positions): {}\n", List(s.missing));
  for (const std::string& why : s.unreadable)
    fmt::print("  unreadable, counted as missing: {}\n", why);
  PrintSlurm(dir, s);
  return s.failed.empty() && s.missing.empty() ? 0 : 1;
}

namespace {

void BindStatusOptions(CLI::App* cmd, StatusOptions* o) {
  cmd->add_option("dir", o->dir, "Sweep or dataset folder")->required()->check(ExistingFolder());
}

}  // namespace

void AddStatusCommand(CLI::App& app, CommandRun* chosen) {
  AddCommand(app, "status",
             "Episodes done, failed and missing in a sweep or dataset folder, its Slurm jobs, and "
             "what to resubmit (exit 1 while some are not done)",
             BindStatusOptions, StatusCommand, chosen);
}

}  // namespace vfg::app
