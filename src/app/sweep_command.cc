#include "app/sweep_command.h"

#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <ctime>
#include <fstream>
#include <memory>
#include <sstream>

#include "app/cli.h"
#include "app/dataset_command.h"
#include "app/machine.h"
#include "core/error.h"
#include "dataset/dataset_folder.h"
#include "run/output_dir.h"
#include "run/plot.h"
#include "run/progress.h"
#include "run/version.h"
#include "sweep/sweep_config.h"
#include "sweep/sweep_results.h"
#include "sweep/sweep_runner.h"

namespace vfg::app {

namespace fs = std::filesystem;

namespace {

const run::OutputKind kSweepOutput{"sweep", "sweep.json"};

// results.csv from every finished episode, and the report once all of them are finished.
// Returns whether all of them are.
bool WriteResults(const fs::path& out, const sweep::SweepConfig& config,
                  const std::vector<sweep::EpisodeSpec>& episodes, bool quiet) {
  const std::vector<sweep::EpisodeResult> results = sweep::CollectResults(out, episodes);
  sweep::WriteResultsCsv(out / "results.csv", sweep::ParameterNames(episodes), results);
  int failed = 0;
  for (const auto& r : results) failed += r.summary.status == cosim::RunStatus::kError;
  if (results.size() == episodes.size()) {
    const std::string problem = run::RunPlotScript("sweep_report.py", {out.string(), config.name});
    if (!problem.empty()) fmt::print(stderr, "warning: report not written: {}\n", problem);
  } else if (!quiet) {
    fmt::print("{} of {} episodes finished: report.md waits for the rest (rerun or merge shards)\n",
               results.size(), episodes.size());
  }
  if (!quiet)
    fmt::print("{}: {} episodes in results.csv ({} failed); results in {}\n", config.name,
               results.size(), failed, out.string());
  return results.size() == episodes.size();
}

// Episode `e` is done for a resubmission: finished, and not an error that a rerun retries.
bool DoneForResubmission(const fs::path& out, const sweep::EpisodeSpec& e, bool retry_errors) {
  return sweep::IsFinished(out, e) && !(retry_errors && sweep::FinishedWithError(out, e));
}

// The sweep as a Slurm array job into `out`.
ArrayJob SweepJob(const SweepOptions& options, const sweep::SweepConfig& config,
                  const std::vector<sweep::EpisodeSpec>& episodes, const fs::path& out) {
  ArrayJob job = ShardedArrayJob("sweep", config.name, options.sweep, out, options.slurm);
  if (options.smoke) job.task_command.push_back("--smoke");
  if (options.no_retry) job.task_command.push_back("--no-retry");
  job.episodes = static_cast<int>(episodes.size());
  job.finished = [&](int position) {
    return DoneForResubmission(out, episodes[static_cast<std::size_t>(position)],
                               !options.no_retry);
  };
  return job;
}

}  // namespace

int SweepCommand(const SweepOptions& options) {
  const sweep::SweepConfig config = sweep::LoadSweepConfig(options.sweep);
  const std::vector<sweep::EpisodeSpec> episodes =
      options.smoke ? sweep::SmokeEpisodes(config) : sweep::EnumerateEpisodes(config);
  const fs::path out = run::NormalizeOutputPath(
      options.out ? *options.out
                  : fs::path("results") / (config.name + (options.smoke ? "_smoke" : "")));
  const Shard shard = options.shard ? ParseShard(*options.shard) : Shard{};
  if (options.workers < 1 || options.workers > 64) throw vfg::Error("--workers must be in [1, 64]");
  if (options.slurm.enabled) {
    if (options.shard)
      throw vfg::Error("--slurm with --shard: the array's tasks are the shards; give one of them");
    ValidateSlurmJob(SweepJob(options, config, episodes, out), options.slurm);
  }
  // Shared by shards and resumed in place, so never replaced; a folder holding other episodes is
  // refused before its sweep.json is rewritten.
  run::PrepareSharedOutputDir(out, kSweepOutput);
  sweep::AdoptEpisodeFolders(out, episodes, options.slurm.enabled ? Shard{} : shard);
  sweep::WriteSweepManifest(out, config, episodes, run::VersionString());
  if (options.slurm.enabled)
    return SubmitArray(SweepJob(options, config, episodes, out), options.slurm);

  sweep::RunnerOptions runner;
  runner.executable = fs::read_symlink("/proc/self/exe");
  runner.out = out;
  runner.workers = options.workers;
  runner.shard = shard;
  runner.retry_errors = !options.no_retry;
  std::unique_ptr<run::ProgressLine> progress;
  int skipped = -1;
  const auto start = std::chrono::steady_clock::now();
  const sweep::RunReport report =
      sweep::RunEpisodes(config, episodes, runner, [&](const sweep::RunProgress& p) {
        if (skipped < 0) {
          skipped = p.skipped;
          progress = std::make_unique<run::ProgressLine>(fmt::format("sweep {}", config.name),
                                                         p.total - p.skipped, !options.quiet);
        }
        progress->Update(p.finished - skipped,
                         fmt::format("{}/{} episodes, {} failed", p.finished, p.total, p.failed));
      });
  if (progress) progress->Finish();
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const int ran = report.progress.finished - report.progress.skipped;
  if (!options.quiet && ran > 0)
    fmt::print("ran {} episodes in {:.1f} s with {} worker(s): {:.2f} episodes per minute\n", ran,
               wall, options.workers, 60.0 * ran / wall);
  WriteResults(out, config, episodes, options.quiet);
  if (report.interrupted) {
    fmt::print(stderr,
               "interrupted: {} of {} episodes of this shard finished; run the same "
               "command again to resume\n",
               report.progress.finished, report.progress.total);
    return 130;
  }
  return 0;
}

int BenchSweepCommand(const BenchSweepOptions& options) {
  sweep::SweepConfig config = sweep::LoadSweepConfig(options.sweep);
  config.smoke.episodes = options.episodes;
  config.smoke.duration_s = options.duration_s;
  const std::vector<sweep::EpisodeSpec> episodes = sweep::SmokeEpisodes(config);
  fmt::print("bench sweep: {} episodes of {:g} s from {} ({})\n", episodes.size(),
             options.duration_s, config.name, MachineDescription());
  for (int workers : {1, 2}) {
    const fs::path out =
        fs::temp_directory_path() / fmt::format("vfgrasp_bench_sweep_{}_{}", ::getpid(), workers);
    fs::remove_all(out);
    sweep::RunnerOptions runner;
    runner.executable = fs::read_symlink("/proc/self/exe");
    runner.out = out;
    runner.workers = workers;
    const auto start = std::chrono::steady_clock::now();
    const sweep::RunReport report = sweep::RunEpisodes(config, episodes, runner);
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    fs::remove_all(out);
    fmt::print("  {} worker(s): {:.1f} s, {:.2f} episodes per minute ({} failed)\n", workers, wall,
               60.0 * report.progress.finished / wall, report.progress.failed);
    if (report.interrupted) return 130;
  }
  return 0;
}

namespace {

// A sweep file of one block over `base`: 4 controllers x `outages` outage lengths x `noises`
// noise levels, every cell a distinct set of overrides (the outage a derived occluder).
std::string GridSweep(const fs::path& base, int outages, int noises) {
  std::string outage, noise;
  for (int i = 0; i < outages; ++i) outage += fmt::format("{}{}", i ? ", " : "", 0.1 + 0.01 * i);
  for (int i = 0; i < noises; ++i) noise += fmt::format("{}{}", i ? ", " : "", 0.05 * i);
  return fmt::format(
      "name: bench_sweep_check\nbase: {}\nfixed: {{occluders: []}}\nblocks:\n"
      "  - name: grid\n    grid:\n      controller.variant: [paper, hold_last, grasp_only, "
      "oracle]\n      outage.duration_s: [{}]\n      camera.realism.noise_sigma: [{}]\n",
      fs::absolute(base).string(), outage, noise);
}

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

int BenchSweepCheckCommand(const BenchSweepCheckOptions& options) {
  const int noises = 100, outages = std::max(1, options.episodes / (4 * noises));
  const fs::path dir =
      fs::temp_directory_path() / fmt::format("vfgrasp_bench_sweep_check_{}", ::getpid());
  fs::remove_all(dir);
  fs::create_directories(dir);
  // The folder goes however the benchmark ends.
  struct RemoveOnExit {
    fs::path dir;
    ~RemoveOnExit() {
      std::error_code ec;
      fs::remove_all(dir, ec);
    }
  } cleanup{dir};
  fmt::print("bench sweep-check: loading and checking sweeps over {} ({}, limit {} episodes)\n",
             options.base.string(), MachineDescription(), sweep::kMaxSweepEpisodes);
  const fs::path grid = dir / "grid.yaml";
  std::ofstream(grid) << GridSweep(options.base, outages, noises);
  // Wall and CPU time: on a busy machine the CPU time is the figure that compares.
  auto start = std::chrono::steady_clock::now();
  const std::clock_t cpu_start = std::clock();
  const sweep::SweepConfig config = sweep::LoadSweepConfig(grid);
  const double check_s = SecondsSince(start);
  const double cpu_s = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  const double episodes = sweep::CountEpisodes(config);
  fmt::print(
      "  a {:.0f}-episode grid (4 x {} x {}) loaded and checked in {:.2f} s, {:.2f} s CPU "
      "({:.3f} ms CPU per episode)\n",
      episodes, outages, noises, check_s, cpu_s, 1e3 * cpu_s / episodes);
  const fs::path huge = dir / "huge.yaml";
  std::ofstream(huge) << GridSweep(options.base, 2500, 100);
  start = std::chrono::steady_clock::now();
  try {
    sweep::LoadSweepConfig(huge);
    fmt::print(stderr, "error: the 10^6-episode grid was accepted\n");
    return 1;
  } catch (const vfg::ConfigError& e) {
    const double refuse_s = SecondsSince(start);
    fmt::print("  a 1000000-episode grid (4 x 2500 x 100) refused in {:.3f} s: {}\n", refuse_s,
               e.reason());
  }
  return 0;
}

int MergeCommand(const MergeOptions& options) {
  if (options.shards.empty()) throw vfg::Error("merge: give the shard folders");
  if (dataset::IsDatasetFolder(options.shards.front()))
    return MergeDatasetCommand(options.shards, options.out, options.quiet);
  if (!fs::is_regular_file(options.shards.front() / "sweep.json"))
    throw vfg::Error(
        fmt::format("merge: {} is neither a sweep folder (sweep.json) nor a dataset "
                    "folder ({} or {})",
                    options.shards.front().string(), dataset::kManifestFile, dataset::kPlanFile));
  const fs::path out =
      run::NormalizeOutputPath(options.out ? *options.out : options.shards.front());
  sweep::CheckShardEpisodes(options.shards);
  // Shared by shards and resumed in place, so never replaced.
  run::PrepareSharedOutputDir(out, kSweepOutput);
  const fs::path sweep_file = sweep::MergeShards(options.shards, out);
  const sweep::SweepConfig config = sweep::LoadSweepConfig(sweep_file);
  // Merged shards of a --smoke run hold the smoke list; use whichever list the shards recorded.
  std::vector<sweep::EpisodeSpec> episodes = sweep::EnumerateEpisodes(config);
  if (!episodes.empty() && !sweep::IsFinished(out, episodes.front())) {
    const std::vector<sweep::EpisodeSpec> smoke = sweep::SmokeEpisodes(config);
    if (!smoke.empty() && sweep::IsFinished(out, smoke.front())) episodes = smoke;
  }
  // Shards written before content ids: their episodes and sweep.json take the current ids (unless
  // the folder holds episodes of neither list, which the results then count as missing).
  try {
    if (sweep::AdoptEpisodeFolders(out, episodes, Shard{}) > 0)
      sweep::WriteSweepManifest(out, config, episodes, run::VersionString());
  } catch (const vfg::Error&) {
  }
  return WriteResults(out, config, episodes, options.quiet) ? 0 : 1;
}

namespace {

void BindSweepOptions(CLI::App* cmd, SweepOptions* o) {
  cmd->add_option("sweep", o->sweep, "Sweep YAML file")->required()->check(ExistingFile());
  cmd->add_option("--out", o->out, "Output folder (default results/<sweep name>/)");
  CLI::Option* workers = cmd->add_option("--workers", o->workers, "Episodes run at once")
                             ->check(CLI::Range(1, 64))
                             ->capture_default_str();
  cmd->add_option("--shard", o->shard, "Run every N-th episode: i/N with 0 <= i < N");
  cmd->add_flag("--smoke", o->smoke, "A few short episodes, to check the sweep end to end");
  cmd->add_flag("--quiet,-q", o->quiet, "No progress display");
  cmd->add_flag("--no-retry", o->no_retry,
                "On resume, keep episodes that ended in 'error' instead of running them again");
  AddSlurmOptions(cmd, &o->slurm);
  workers->excludes("--slurm");
}

void BindMergeOptions(CLI::App* cmd, MergeOptions* o) {
  cmd->add_option("shards", o->shards, "Shard folders")->required()->check(ExistingFolder());
  cmd->add_option("--out", o->out, "Merged folder (default: the first shard folder)");
  cmd->add_flag("--quiet,-q", o->quiet, "No summary line");
}

void BindBenchSweepOptions(CLI::App* cmd, BenchSweepOptions* o) {
  cmd->add_option("--sweep", o->sweep, "Sweep file")->check(ExistingFile())->capture_default_str();
  cmd->add_option("--episodes", o->episodes, "Episodes per run")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  cmd->add_option("--duration", o->duration_s, "Simulated seconds per episode")
      ->check(BenchSeconds())
      ->capture_default_str();
}

void BindBenchSweepCheckOptions(CLI::App* cmd, BenchSweepCheckOptions* o) {
  cmd->add_option("--base", o->base, "Base scenario of the grid")
      ->check(ExistingFile())
      ->capture_default_str();
  cmd->add_option("--episodes", o->episodes, "Episodes of the grid checked")
      ->check(CLI::Range(400, 100000))
      ->capture_default_str();
}

}  // namespace

void AddSweepCommand(CLI::App& app, CommandRun* chosen) {
  AddCommand(app, "sweep",
             "Run a sweep of episodes (parallel, resumable, shardable) and report on it",
             BindSweepOptions, SweepCommand, chosen);
}

void AddMergeCommand(CLI::App& app, CommandRun* chosen) {
  AddCommand(app, "merge",
             "Join the shard folders of one sweep or one dataset (exit 1 while some are missing)",
             BindMergeOptions, MergeCommand, chosen);
}

void AddBenchSweepCommand(CLI::App& bench, CommandRun* chosen) {
  AddCommand(bench, "sweep", "Episodes per minute of a sweep with 1 and 2 workers",
             BindBenchSweepOptions, BenchSweepCommand, chosen);
}

void AddBenchSweepCheckCommand(CLI::App& bench, CommandRun* chosen) {
  AddCommand(bench, "sweep-check",
             "Time to load and check a 10000-episode sweep grid and to refuse 10^6",
             BindBenchSweepCheckOptions, BenchSweepCheckCommand, chosen);
}

}  // namespace vfg::app
