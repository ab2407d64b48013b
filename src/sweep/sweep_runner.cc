#include "sweep/sweep_runner.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <pthread.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "core/error.h"
#include "core/files.h"
#include "cosim/summary_json.h"

namespace vfg::sweep {

namespace fs = std::filesystem;

std::atomic<bool>& InterruptFlag() {
  static std::atomic<bool> flag{false};
  return flag;
}

fs::path EpisodeDir(const fs::path& out, int index) {
  return out / "episodes" / fmt::format("{:06d}", index);
}

namespace {

void OnSignal(int) { InterruptFlag() = true; }

nlohmann::json ParamsJson(const EpisodeSpec& e) {
  nlohmann::json params = nlohmann::json::object();
  for (const auto& [name, value] : e.parameters) params[name] = value;
  return {{"index", e.index}, {"id", e.id},           {"id_scheme", kEpisodeIdScheme},
          {"block", e.block}, {"parameters", params}, {"overrides", e.overrides}};
}

std::string ReadText(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// In the forked child (only async-signal-safe calls): die with the parent, redirect stdout to
// /dev/null and stderr to `log`, exec. Exit code 127 if anything fails before the exec.
[[noreturn]] void ExecChild(pid_t parent, char* const* argv, const char* log) {
  if (prctl(PR_SET_PDEATHSIG, SIGKILL) != 0 || getppid() != parent) _exit(127);
  const int null_fd = open("/dev/null", O_WRONLY);
  const int log_fd = open(log, O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (null_fd < 0 || log_fd < 0 || dup2(null_fd, STDOUT_FILENO) < 0 ||
      dup2(log_fd, STDERR_FILENO) < 0)
    _exit(127);
  execv(argv[0], argv);
  _exit(127);
}

// One child `vfgrasp run`; returns its wait status. stderr goes to `log`.
int RunChild(const RunnerOptions& o, const SweepConfig& c, const EpisodeSpec& e,
             const fs::path& log, std::atomic<pid_t>* pid_out) {
  std::vector<std::string> args = {
      o.executable.string(), "run",   c.base_scenario.string(),           "--quiet",
      "--no-video",          "--out", EpisodeDir(o.out, e.index).string()};
  for (const std::string& s : o.extra_overrides) args.insert(args.end(), {"--set", s});
  for (const std::string& s : e.overrides) args.insert(args.end(), {"--set", s});
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string log_path = log.string();
  const pid_t parent = getpid();
  // Stop signals wait until the child has its default handlers (a signal between fork and exec
  // would otherwise run the sweep's handler in the child's copy and be lost).
  sigset_t stops, old_mask;
  sigemptyset(&stops);
  for (int sig : {SIGTERM, SIGINT, SIGHUP}) sigaddset(&stops, sig);
  pthread_sigmask(SIG_BLOCK, &stops, &old_mask);
  const pid_t pid = fork();
  if (pid == 0) {
    struct sigaction default_action = {};
    default_action.sa_handler = SIG_DFL;
    for (int sig : {SIGTERM, SIGINT, SIGHUP}) sigaction(sig, &default_action, nullptr);
    pthread_sigmask(SIG_SETMASK, &old_mask, nullptr);
    ExecChild(parent, argv.data(), log_path.c_str());
  }
  pthread_sigmask(SIG_SETMASK, &old_mask, nullptr);
  if (pid < 0) throw vfg::Error(fmt::format("cannot start {}: {}", argv[0], std::strerror(errno)));
  *pid_out = pid;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return status;
}

// Records an episode the child could not finish, as a result of its own.
void RecordError(const fs::path& out, const EpisodeSpec& e, const std::string& detail) {
  const fs::path dir = EpisodeDir(out, e.index);
  const fs::path staging = dir.parent_path() / fmt::format(".{}.error", dir.filename().string());
  fs::remove_all(staging);
  fs::create_directories(staging);
  std::ofstream(staging / "summary.json") << cosim::ErrorSummaryJson(detail).dump(2) << '\n';
  std::ofstream(staging / "params.json") << ParamsJson(e).dump(2) << '\n';
  fs::remove_all(dir);
  fs::rename(staging, dir);
}

// Hidden leftovers of interrupted runs of the episodes `owned` (staging folders, logs).
void RemoveLeftovers(const RunnerOptions& o, const std::set<int>& owned) {
  for (const auto& entry : fs::directory_iterator(o.out / "episodes")) {
    const std::string name = entry.path().filename().string();
    if (name.size() < 8 || name[0] != '.') continue;
    int index = -1;
    try {
      index = std::stoi(name.substr(1, 6));
    } catch (const std::exception&) {
      continue;
    }
    if (owned.count(index)) fs::remove_all(entry.path());
  }
}

}  // namespace

bool FinishedWithError(const fs::path& out, const EpisodeSpec& e) {
  if (!IsFinished(out, e)) return false;
  try {
    const fs::path file = EpisodeDir(out, e.index) / "summary.json";
    return cosim::ReadSummary(nlohmann::json::parse(ReadText(file)), file.string()).status ==
           cosim::RunStatus::kError;
  } catch (const std::exception&) {
    return true;  // an unreadable summary is no result
  }
}

namespace {

enum class Recorded { kNone, kThis, kLegacy, kOther };

// What the episode's folder holds: nothing finished, this episode (by its id, or by a legacy id
// in a params.json of before content ids), or something else (another episode, or a params.json
// without its summary.json, which the sweep never leaves).
Recorded RecordedAs(const fs::path& out, const EpisodeSpec& e) {
  const fs::path dir = EpisodeDir(out, e.index);
  if (!fs::exists(dir / "params.json")) return Recorded::kNone;
  try {
    const nlohmann::json p = nlohmann::json::parse(ReadText(dir / "params.json"));
    const std::string id = p.value("id", std::string());
    Recorded r = Recorded::kOther;
    if (id == e.id)
      r = Recorded::kThis;
    else if (!p.contains("id_scheme") &&
             std::find(e.legacy_ids.begin(), e.legacy_ids.end(), id) != e.legacy_ids.end())
      r = Recorded::kLegacy;
    return fs::exists(dir / "summary.json") ? r : Recorded::kOther;
  } catch (const nlohmann::json::exception&) {
    return Recorded::kOther;
  }
}

// Whether the episode's folder has a params.json of vfgrasp before content ids (no id_scheme).
bool WrittenBeforeContentIds(const fs::path& out, const EpisodeSpec& e) {
  try {
    return !nlohmann::json::parse(ReadText(EpisodeDir(out, e.index) / "params.json"))
                .contains("id_scheme");
  } catch (const nlohmann::json::exception&) {
    return false;
  }
}

}  // namespace

bool IsFinished(const fs::path& out, const EpisodeSpec& e) {
  const Recorded r = RecordedAs(out, e);
  return r == Recorded::kThis || r == Recorded::kLegacy;
}

int AdoptEpisodeFolders(const fs::path& out, const std::vector<EpisodeSpec>& episodes,
                        const Shard& shard) {
  std::vector<const EpisodeSpec*> legacy;
  for (std::size_t position = 0; position < episodes.size(); ++position) {
    const EpisodeSpec& e = episodes[position];
    if (!shard.Owns(static_cast<int>(position))) continue;
    const Recorded r = RecordedAs(out, e);
    if (r == Recorded::kOther && WrittenBeforeContentIds(out, e))
      throw vfg::Error(fmt::format(
          "{} holds episode {} under an id of vfgrasp before content ids, which hashed the base "
          "scenario's path as spelled: run with the sweep file's path spelled as that run did "
          "(or absolute) once to convert the folder, or use a new --out",
          EpisodeDir(out, e.index).string(), e.index));
    if (r == Recorded::kOther)
      throw vfg::Error(fmt::format(
          "{} holds episode {} of a different sweep (the sweep file or its base scenario "
          "changed?): use a new --out",
          EpisodeDir(out, e.index).string(), e.index));
    if (r == Recorded::kLegacy) legacy.push_back(&e);
  }
  for (const EpisodeSpec* e : legacy)
    WriteFileAtomically(EpisodeDir(out, e->index) / "params.json", ParamsJson(*e).dump(2) + "\n");
  return static_cast<int>(legacy.size());
}

RunReport RunEpisodes(const SweepConfig& config, const std::vector<EpisodeSpec>& episodes,
                      const RunnerOptions& options,
                      const std::function<void(const RunProgress&)>& on_progress) {
  if (options.shard.count < 1 || options.shard.index < 0 ||
      options.shard.index >= options.shard.count)
    throw vfg::Error(fmt::format("bad shard {}", options.shard.Text()));
  // A folder holding another episode under this index means the sweep file changed.
  AdoptEpisodeFolders(options.out, episodes, options.shard);
  fs::create_directories(options.out / "episodes");

  std::vector<const EpisodeSpec*> todo;
  std::set<int> owned;
  RunReport report;
  for (std::size_t position = 0; position < episodes.size(); ++position) {
    const EpisodeSpec& e = episodes[position];
    if (!options.shard.Owns(static_cast<int>(position))) continue;
    owned.insert(e.index);
    ++report.progress.total;
    if (options.retry_errors && FinishedWithError(options.out, e)) {
      fs::remove_all(EpisodeDir(options.out, e.index));  // the sweep's own error record
      todo.push_back(&e);
    } else if (IsFinished(options.out, e)) {
      ++report.progress.finished;
      ++report.progress.skipped;
    } else {
      todo.push_back(&e);
    }
  }
  if (on_progress) on_progress(report.progress);
  RemoveLeftovers(options, owned);

  InterruptFlag() = false;
  struct sigaction action = {}, old_int = {}, old_term = {};
  action.sa_handler = OnSignal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, &old_int);
  sigaction(SIGTERM, &action, &old_term);

  std::mutex mutex;
  std::atomic<std::size_t> next{0};
  const std::size_t slots = static_cast<std::size_t>(std::max(1, options.workers));
  const std::unique_ptr<std::atomic<pid_t>[]> running(new std::atomic<pid_t>[slots]);
  for (std::size_t s = 0; s < slots; ++s) running[s] = 0;
  std::exception_ptr failure;
  const auto worker = [&](std::size_t slot) {
    while (!InterruptFlag()) {
      const std::size_t k = next++;
      if (k >= todo.size()) return;
      const EpisodeSpec& e = *todo[k];
      const fs::path log = options.out / "episodes" / fmt::format(".{:06d}.stderr", e.index);
      try {
        const int status = RunChild(options, config, e, log, &running[slot]);
        running[slot] = 0;
        // A child ended by SIGTERM, SIGINT or SIGHUP was stopped from outside (Slurm's scancel
        // or time limit, Ctrl-C: they signal the children too, maybe before the sweep itself):
        // it stops the sweep, like the sweep's own signal, and its episode stays unfinished.
        if (WIFSIGNALED(status) && (WTERMSIG(status) == SIGTERM || WTERMSIG(status) == SIGINT ||
                                    WTERMSIG(status) == SIGHUP))
          InterruptFlag() = true;
        if (InterruptFlag()) {  // stopped with the sweep: leave it unfinished, without its log
          std::error_code ignored;
          fs::remove(log, ignored);
          return;
        }
        const bool exited = WIFEXITED(status);
        const int code = exited ? WEXITSTATUS(status) : -1;
        const bool has_summary = fs::exists(EpisodeDir(options.out, e.index) / "summary.json");
        bool failed = false;
        if (exited && (code == 0 || code == 1) && has_summary) {
          WriteFileAtomically(EpisodeDir(options.out, e.index) / "params.json",
                              ParamsJson(e).dump(2) + "\n");
        } else {
          std::string detail = exited
                                   ? fmt::format("vfgrasp run exited with {}", code)
                                   : fmt::format("vfgrasp run died of signal {}", WTERMSIG(status));
          const std::string err = ReadText(log);
          if (!err.empty()) detail = fmt::format("{}: {}", detail, err.substr(0, 2000));
          RecordError(options.out, e, detail);
          failed = true;
        }
        fs::remove(log);
        std::lock_guard<std::mutex> lock(mutex);
        ++report.progress.finished;
        if (failed) ++report.progress.failed;
        if (on_progress) on_progress(report.progress);
      } catch (...) {
        std::error_code ignored;
        fs::remove(log, ignored);
        std::lock_guard<std::mutex> lock(mutex);
        failure = std::current_exception();
        InterruptFlag() = true;
        return;
      }
    }
  };
  std::vector<std::thread> threads;
  for (std::size_t s = 0; s < slots; ++s) threads.emplace_back(worker, s);
  // Forward an interruption to children that did not get the terminal's signal.
  while (true) {
    if (InterruptFlag()) {
      for (std::size_t s = 0; s < slots; ++s)
        if (const pid_t pid = running[s]; pid > 0) kill(pid, SIGTERM);
      break;
    }
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (report.progress.finished == report.progress.total) break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  for (std::thread& t : threads) t.join();
  sigaction(SIGINT, &old_int, nullptr);
  sigaction(SIGTERM, &old_term, nullptr);
  if (failure) std::rethrow_exception(failure);
  report.interrupted = InterruptFlag() && report.progress.finished < report.progress.total;
  return report;
}

}  // namespace vfg::sweep
