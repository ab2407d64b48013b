#include "app/dataset_command.h"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "app/bench_result.h"
#include "app/cli.h"
#include "app/machine.h"
#include "core/error.h"
#include "core/files.h"
#include "core/shard.h"
#include "dataset/dataset_config.h"
#include "dataset/dataset_folder.h"
#include "dataset/dataset_generator.h"
#include "run/output_dir.h"
#include "run/progress.h"
#include "run/version.h"

namespace vfg::app {

using dataset::DatasetConfig;
using dataset::EpisodeResult;
using dataset::GenerateDataset;
using dataset::GenerateOptions;
using dataset::GenerationSummary;
using dataset::GenerationTimes;
using dataset::LoadDatasetConfig;
namespace fs = std::filesystem;

namespace {

const run::OutputKind kDatasetOutput{"dataset", dataset::kManifestFile};

void PrintTimes(const GenerationSummary& s) {
  const GenerationTimes& t = s.times;
  const double total = t.loop + t.label + t.write;
  const double per = s.frames > 0 ? 1e3 / static_cast<double>(s.frames) : 0.0;
  fmt::print(
      "  worker time per image written: loop {:.1f} ms, labels {:.1f} ms, PNG+JSON {:.1f} ms "
      "({:.0f} / {:.0f} / {:.0f} %)\n",
      t.loop * per, t.label * per, t.write * per, 100 * t.loop / total, 100 * t.label / total,
      100 * t.write / total);
}

// Every regular file under `root`, by relative path, with its bytes.
std::map<std::string, std::string> ReadTree(const fs::path& root) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(root)) {
    if (!entry.is_regular_file()) continue;
    std::ifstream in(entry.path(), std::ios::binary);
    files[fs::relative(entry.path(), root).generic_string()] =
        std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  return files;
}

void PrintStatuses(const GenerationSummary& s) {
  std::map<std::string, int> statuses;
  for (const EpisodeResult& r : s.episodes) ++statuses[EnumName(r.summary.status)];
  std::string text;
  for (const auto& [name, count] : statuses)
    text += fmt::format("{}{} {}", text.empty() ? "" : ", ", count, name);
  fmt::print("{} episodes ({}), {} images in {:.1f} s ({:.1f} images/s)", s.episodes.size(),
             text.empty() ? "none run" : text, s.frames, s.wall_time_s,
             static_cast<double>(s.frames) / std::max(s.wall_time_s, 1e-9));
}

// Runs the shard's unfinished episodes into the shared folder `out`.
int RunDatasetShard(const DatasetOptions& options, const DatasetConfig& config, const Shard& shard,
                    const fs::path& out) {
  run::PrepareSharedOutputDir(out, kDatasetOutput);
  std::unique_ptr<run::ProgressLine> progress;
  GenerateOptions generate;
  generate.workers = options.workers;
  generate.version = run::VersionString();
  generate.shard = shard;
  generate.on_start = [&](int episodes) {
    progress = std::make_unique<run::ProgressLine>(
        fmt::format("dataset {} shard {}", config.name, shard.Text()),
        episodes * config.EpisodeDuration(), !options.quiet);
  };
  generate.progress = [&](double done_s, std::int64_t frames) {
    progress->Update(done_s, fmt::format("{} images", frames));
  };
  const GenerationSummary s = GenerateDataset(config, out, generate);
  if (progress) progress->Finish();
  if (!options.quiet) {
    fmt::print("dataset {} shard {}: ", config.name, shard.Text());
    PrintStatuses(s);
    fmt::print(", {} already in {}\n", s.already_there, out.string());
    const dataset::DatasetFolderState state = dataset::ReadDatasetFolder(out);
    if (s.complete)
      fmt::print("every episode is in: {} is a complete dataset\n", out.string());
    else
      fmt::print("{} of {} episodes in {}; {} appears with the last one (vfgrasp status {})\n",
                 state.committed.size(), state.plan.episodes, out.string(), dataset::kManifestFile,
                 out.string());
  }
  return 0;
}

int SubmitDataset(const DatasetOptions& options, const DatasetConfig& config, const fs::path& out) {
  ArrayJob job = ShardedArrayJob("dataset", config.name, options.config, out, options.slurm);
  job.episodes = config.episodes;
  ValidateSlurmJob(job, options.slurm);
  run::PrepareSharedOutputDir(out, kDatasetOutput);
  // The shared files and the plan now, so that `vfgrasp status` and the tasks find them.
  const dataset::DatasetPlan plan = dataset::PrepareDataset(config, out, run::VersionString());
  job.finished = [&](int e) { return dataset::SceneCommitted(out, plan, e); };
  return SubmitArray(job, options.slurm);
}

}  // namespace

int DatasetCommand(const DatasetOptions& options) {
  const DatasetConfig config = LoadDatasetConfig(options.config);
  if (options.workers < 1 || options.workers > 64)
    throw vfg::Error(fmt::format("--workers {} must be in [1, 64]", options.workers));
  const fs::path out =
      run::NormalizeOutputPath(options.out ? *options.out : fs::path("results") / config.name);
  const Shard shard = options.shard ? ParseShard(*options.shard) : Shard{};
  if ((options.slurm.enabled || options.shard) && options.force)
    throw vfg::Error("--force replaces a whole dataset; shards and --slurm add to a shared folder");
  if (options.slurm.enabled) {
    if (options.shard)
      throw vfg::Error("--slurm with --shard: the array's tasks are the shards; give one of them");
    return SubmitDataset(options, config, out);
  }
  if (options.shard) return RunDatasetShard(options, config, shard, out);

  const double total_s = config.episodes * config.EpisodeDuration();
  run::StagedOutputDir staging(out, kDatasetOutput, options.force);
  run::ProgressLine progress(fmt::format("dataset {}", config.name), total_s, !options.quiet);
  GenerateOptions generate;
  generate.workers = options.workers;
  generate.version = run::VersionString();
  generate.progress = [&](double done_s, std::int64_t frames) {
    progress.Update(done_s, fmt::format("{} images", frames));
  };
  const GenerationSummary s = GenerateDataset(config, staging.path(), generate);
  progress.Finish();
  staging.Commit();
  if (!options.quiet) {
    fmt::print("dataset {}: ", config.name);
    PrintStatuses(s);
    fmt::print(", {} worker{} -> {}\n", options.workers, options.workers == 1 ? "" : "s",
               staging.target().string());
    PrintTimes(s);
  }
  return 0;
}

int MergeDatasetCommand(const std::vector<fs::path>& shards, const std::optional<fs::path>& out_arg,
                        bool quiet) {
  const fs::path out = run::NormalizeOutputPath(out_arg ? *out_arg : shards.front());
  run::CheckOutputTarget(out, kDatasetOutput, false);
  const dataset::DatasetFolderState state = dataset::MergeDatasetFolders(
      shards, out, [&] { run::PrepareSharedOutputDir(out, kDatasetOutput); });
  if (!quiet) {
    if (state.complete)
      fmt::print("{}: complete dataset, {} episodes\n", out.string(), state.plan.episodes);
    else
      fmt::print("{}: {} of {} episodes in; {} waits for the rest (vfgrasp status {})\n",
                 out.string(), state.committed.size(), state.plan.episodes, dataset::kManifestFile,
                 out.string());
  }
  return state.complete ? 0 : 1;
}

int BenchDatasetCommand(const BenchDatasetOptions& options) {
  const run::OutputKind kind{"bench dataset", "bench_dataset.json"};
  CheckBenchOut(options.out, kind);
  if (options.episodes < 1 || options.duration_s <= 0.0)
    throw vfg::Error("bench dataset: --episodes must be >= 1 and --duration > 0");
  std::vector<std::string> overrides = {fmt::format("episodes={}", options.episodes),
                                        fmt::format("duration_s={}", options.duration_s)};
  if (options.save_every_k_frames)
    overrides.push_back(fmt::format("save_every_k_frames={}", *options.save_every_k_frames));
  const DatasetConfig config = LoadDatasetConfig(options.config, overrides);
  const cam::Intrinsics& k = config.base.main_camera().camera.intrinsics;
  fmt::print(
      "bench dataset: {} ({}), {} episodes x {:g} s, every {} frame(s) of {}x{} at {:g} "
      "fps\n",
      config.name, options.config.string(), config.episodes, config.EpisodeDuration(),
      config.save_every_k_frames, k.width, k.height, config.base.main_camera().camera.timing.fps);

  nlohmann::json results = nlohmann::json::array();
  std::optional<std::map<std::string, std::string>> reference;
  bool identical = true;
  for (int workers : options.workers) {
    const fs::path dir =
        fs::temp_directory_path() / fmt::format("vfgrasp_bench_dataset_{}_{}", ::getpid(), workers);
    fs::remove_all(dir);
    GenerateOptions generate;
    generate.workers = workers;
    generate.version = run::VersionString();
    const GenerationSummary s = GenerateDataset(config, dir, generate);
    const double fps = static_cast<double>(s.frames) / s.wall_time_s;
    fmt::print("  {} worker{}: {} images in {:.2f} s = {:.1f} images/s\n", workers,
               workers == 1 ? " " : "s", s.frames, s.wall_time_s, fps);
    PrintTimes(s);
    std::map<std::string, std::string> tree = ReadTree(dir);
    if (reference && tree != *reference) identical = false;
    if (!reference) reference = std::move(tree);
    fs::remove_all(dir);
    results.push_back(
        {{"workers", workers},
         {"images", s.frames},
         {"wall_time_s", s.wall_time_s},
         {"images_per_s", fps},
         {"worker_seconds",
          {{"loop", s.times.loop}, {"label", s.times.label}, {"write", s.times.write}}}});
  }
  fmt::print("  datasets written with {} worker counts are {}\nmachine: {}\n",
             options.workers.size(), identical ? "byte-identical" : "DIFFERENT",
             MachineDescription());
  if (options.out)
    WriteBenchResult(*options.out, kind, "dataset",
                     {{"config", options.config.string()},
                      {"episodes", config.episodes},
                      {"episode_duration_s", config.EpisodeDuration()},
                      {"save_every_k_frames", config.save_every_k_frames},
                      {"width", k.width},
                      {"height", k.height},
                      {"results", results},
                      {"identical", identical}});
  return identical ? 0 : 1;
}

namespace {

void BindDatasetOptions(CLI::App* cmd, DatasetOptions* o) {
  cmd->add_option("dataset", o->config, "Dataset YAML file")->required()->check(ExistingFile());
  cmd->add_option("--out", o->out, "Output folder (default results/<dataset name>/)");
  CLI::Option* workers =
      cmd->add_option("--workers", o->workers, "Episodes generated at once (threads)")
          ->check(CLI::Range(1, 64))
          ->capture_default_str();
  cmd->add_option("--shard", o->shard,
                  "Generate the episodes with index i mod N into --out, shared with the other "
                  "shards: i/N with 0 <= i < N");
  cmd->add_flag("--quiet,-q", o->quiet, "No progress display or final report");
  cmd->add_flag("--force", o->force,
                "Replace an --out folder even if it does not hold a previous dataset");
  AddSlurmOptions(cmd, &o->slurm);
  workers->excludes("--slurm");
}

void BindBenchDatasetOptions(CLI::App* cmd, BenchDatasetOptions* o) {
  cmd->add_option("--config", o->config, "Dataset file")
      ->check(ExistingFile())
      ->capture_default_str();
  cmd->add_option("--episodes", o->episodes, "Episodes per timing")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  cmd->add_option("--duration", o->duration_s, "Simulated seconds per episode")
      ->check(BenchSeconds())
      ->capture_default_str();
  cmd->add_option("--every", o->save_every_k_frames,
                  "Write every K-th camera frame (default: the file's)")
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--workers", o->workers, "Worker counts to time")
      ->delimiter(',')
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  cmd->add_option("--out", o->out, "Folder for bench_dataset.json");
}

}  // namespace

void AddDatasetCommand(CLI::App& app, CommandRun* chosen) {
  AddCommand(app, "dataset", "Generate a BOP dataset of randomised vision-in-the-loop episodes",
             BindDatasetOptions, DatasetCommand, chosen);
}

void AddBenchDatasetCommand(CLI::App& bench, CommandRun* chosen) {
  AddCommand(bench, "dataset",
             "Dataset frames written per second (RGB, depth, masks, labels), 1 and 2 workers",
             BindBenchDatasetOptions, BenchDatasetCommand, chosen);
}

}  // namespace vfg::app
