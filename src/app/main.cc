// vfgrasp: the command-line front end. Each subcommand lives in its own file; this one only
// parses arguments and turns errors into messages and exit codes (0 ok, 1 run failed, 2 input).

#include <fmt/format.h>
#include <malloc.h>
#include <signal.h>
#include <spdlog/spdlog.h>
#include <sys/stat.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "app/bench_command.h"
#include "app/dataset_command.h"
#include "app/output_dir.h"
#include "app/plot.h"
#include "app/render_command.h"
#include "app/run_command.h"
#include "app/status_command.h"
#include "app/sweep_command.h"
#include "app/version.h"
#include "core/error.h"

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

const CLI::Validator kExistingFile([](std::string& text) { return PathProblem(text, false); },
                                   "FILE");
const CLI::Validator kExistingFolder([](std::string& text) { return PathProblem(text, true); },
                                     "DIR");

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

// --slurm and the options of its submission, shared by `sweep` and `dataset`.
void AddSlurmOptions(CLI::App* cmd, vfg::app::SlurmOptions* slurm) {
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

// A benchmark's --duration: a finite number of seconds > 0, at most a day. (CLI::PositiveNumber
// refused 0 with its range printed as two 309-digit numbers, and let nan through.)
constexpr double kMaxBenchSeconds = 86400.0;
CLI::Validator BenchSeconds() {
  return CLI::Validator(
      [](std::string& input) -> std::string {
        double seconds = 0.0;
        if (CLI::detail::lexical_cast(input, seconds) && std::isfinite(seconds) && seconds > 0.0 &&
            seconds <= kMaxBenchSeconds)
          return {};
        return fmt::format("'{}' is not a duration: give simulated seconds > 0 and <= {}", input,
                           kMaxBenchSeconds);
      },
      fmt::format("SECONDS in (0, {}]", kMaxBenchSeconds));
}

}  // namespace

int main(int argc, char** argv) {
  // Keep freed heap memory mapped: otherwise glibc returns the renderer's buffers to the kernel
  // and the tag detector's allocations page-fault again after every render (measured 3.5 ms
  // instead of 1.0 ms per detection).
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  // Ctrl-C, kill and a closed terminal remove the staging folders; a file size limit (ulimit -f)
  // makes a write fail (EFBIG, reported with the file) instead of killing the process.
  vfg::app::RemoveStagingOnStopSignals();
  ::signal(SIGXFSZ, SIG_IGN);
  CLI::App app{
      "vfgrasp: vision-in-the-loop grasping and manipulation simulator\n"
      "(Kawamura, Tahara, Kurazume, Hasegawa: robust grasping against lack of real-time "
      "object information)"};
  app.set_version_flag("--version", vfg::app::VersionString());
  app.require_subcommand(1);

  vfg::app::RunOptions run;
  std::string run_out;
  CLI::App* run_cmd = app.add_subcommand("run", "Run one scenario and write its results");
  run_cmd->add_option("scenario", run.scenario, "Scenario YAML file")
      ->required()
      ->check(kExistingFile);
  run_cmd->add_option("--out", run_out, "Output folder (default results/<scenario name>/)");
  run_cmd->add_flag("--quiet,-q", run.quiet, "No progress display or final report");
  run_cmd->add_flag("--no-video", run.no_video, "Do not write camera.mp4");
  run_cmd->add_flag("--force", run.force,
                    "Replace an --out folder even if it does not hold a previous run result");
  run_cmd->add_option("--set", run.overrides,
                      "Override a scenario field, e.g. --set controller.finger_damping_scale=7 "
                      "(repeatable)");

  vfg::app::RenderOptions render;
  std::string render_out;
  CLI::App* render_cmd =
      app.add_subcommand("render", "Render the camera's view of a scenario at one instant");
  render_cmd->add_option("scenario", render.scenario, "Scenario YAML file (needs a camera)")
      ->required()
      ->check(kExistingFile);
  render_cmd->add_option("--at", render.at_s, "Simulated time to render [s], in [0, duration_s]")
      ->capture_default_str();
  render_cmd->add_option("--out", render_out,
                         "Output folder (default results/<name>/render_<T>s/)");
  render_cmd->add_option("--set", render.overrides, "Override a scenario field (repeatable)");
  render_cmd->add_flag("--quiet,-q", render.quiet, "No progress display");
  render_cmd->add_flag("--force", render.force,
                       "Replace an --out folder even if it does not hold a previous render");

  vfg::app::SweepOptions sweep;
  std::string sweep_out, sweep_shard;
  CLI::App* sweep_cmd = app.add_subcommand(
      "sweep", "Run a sweep of episodes (parallel, resumable, shardable) and report on it");
  sweep_cmd->add_option("sweep", sweep.sweep, "Sweep YAML file")->required()->check(kExistingFile);
  sweep_cmd->add_option("--out", sweep_out, "Output folder (default results/<sweep name>/)");
  CLI::Option* sweep_workers =
      sweep_cmd->add_option("--workers", sweep.workers, "Episodes run at once")
          ->check(CLI::Range(1, 64))
          ->capture_default_str();
  sweep_cmd->add_option("--shard", sweep_shard, "Run every N-th episode: i/N with 0 <= i < N");
  sweep_cmd->add_flag("--smoke", sweep.smoke,
                      "A few short episodes, to check the sweep end to end");
  sweep_cmd->add_flag("--quiet,-q", sweep.quiet, "No progress display");
  sweep_cmd->add_flag(
      "--no-retry", sweep.no_retry,
      "On resume, keep episodes that ended in 'error' instead of running them again");
  AddSlurmOptions(sweep_cmd, &sweep.slurm);
  sweep_workers->excludes("--slurm");

  vfg::app::DatasetOptions dataset;
  std::string dataset_out, dataset_shard;
  CLI::App* dataset_cmd = app.add_subcommand(
      "dataset", "Generate a BOP dataset of randomised vision-in-the-loop episodes");
  dataset_cmd->add_option("dataset", dataset.config, "Dataset YAML file")
      ->required()
      ->check(kExistingFile);
  dataset_cmd->add_option("--out", dataset_out, "Output folder (default results/<dataset name>/)");
  CLI::Option* dataset_workers =
      dataset_cmd->add_option("--workers", dataset.workers, "Episodes generated at once (threads)")
          ->check(CLI::Range(1, 64))
          ->capture_default_str();
  dataset_cmd->add_option("--shard", dataset_shard,
                          "Generate the episodes with index i mod N into --out, shared with the "
                          "other shards: i/N with 0 <= i < N");
  dataset_cmd->add_flag("--quiet,-q", dataset.quiet, "No progress display or final report");
  dataset_cmd->add_flag("--force", dataset.force,
                        "Replace an --out folder even if it does not hold a previous dataset");
  AddSlurmOptions(dataset_cmd, &dataset.slurm);
  dataset_workers->excludes("--slurm");

  vfg::app::MergeOptions merge;
  std::string merge_out;
  CLI::App* merge_cmd = app.add_subcommand(
      "merge",
      "Join the shard folders of one sweep or one dataset (exit 1 while some are missing)");
  merge_cmd->add_option("shards", merge.shards, "Shard folders")
      ->required()
      ->check(kExistingFolder);
  merge_cmd->add_option("--out", merge_out, "Merged folder (default: the first shard folder)");
  merge_cmd->add_flag("--quiet,-q", merge.quiet, "No summary line");

  vfg::app::StatusOptions status;
  CLI::App* status_cmd = app.add_subcommand(
      "status",
      "Episodes done, failed and missing in a sweep or dataset folder, its Slurm jobs, and what "
      "to resubmit (exit 1 while some are not done)");
  status_cmd->add_option("dir", status.dir, "Sweep or dataset folder")
      ->required()
      ->check(kExistingFolder);

  CLI::App* bench_cmd = app.add_subcommand("bench", "Benchmarks that print their figures");
  bench_cmd->require_subcommand(1);
  vfg::app::BenchSimOptions bench_sim;
  bench_sim.scenario = vfg::app::SourceRoot() / "experiments" / "paper_ground_truth.yaml";
  std::string bench_sim_out;
  CLI::App* bench_sim_cmd =
      bench_cmd->add_subcommand("sim", "Physics + control steps per second and real-time factor");
  bench_sim_cmd->add_option("--scenario", bench_sim.scenario, "Scenario to time")
      ->check(kExistingFile)
      ->capture_default_str();
  bench_sim_cmd->add_option("--duration", bench_sim.duration_s, "Simulated seconds per repeat")
      ->check(BenchSeconds())
      ->capture_default_str();
  bench_sim_cmd->add_option("--repeat", bench_sim.repeat, "Repeats (the median is reported)")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  bench_sim_cmd->add_option("--out", bench_sim_out, "Folder for bench_sim.json");

  vfg::app::BenchRenderOptions bench_render;
  bench_render.scenario = bench_sim.scenario;
  std::string bench_render_out;
  CLI::App* bench_render_cmd = bench_cmd->add_subcommand(
      "render", "Frames per second of the camera's view of a scenario (640x480, 1280x720)");
  bench_render_cmd->add_option("--scenario", bench_render.scenario, "Scenario with a camera")
      ->check(kExistingFile)
      ->capture_default_str();
  bench_render_cmd->add_option("--frames", bench_render.frames, "Frames timed per mode")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  bench_render_cmd->add_option("--set", bench_render.overrides,
                               "Override a scenario field, e.g. --set scene.shadows=true "
                               "(repeatable)");
  bench_render_cmd->add_option("--out", bench_render_out, "Folder for bench_render.json");

  vfg::app::BenchLoopOptions bench_loop;
  bench_loop.scenario = vfg::app::SourceRoot() / "experiments" / "fig4.yaml";
  std::string bench_loop_out;
  CLI::App* bench_loop_cmd = bench_cmd->add_subcommand(
      "loop", "Real-time factor of the closed vision loop, split by stage");
  bench_loop_cmd->add_option("--scenario", bench_loop.scenario, "Scenario with a camera")
      ->check(kExistingFile)
      ->capture_default_str();
  bench_loop.sim_scenario = vfg::app::SourceRoot() / "experiments" / "paper_ground_truth.yaml";
  bench_loop_cmd
      ->add_option("--sim-scenario", bench_loop.sim_scenario,
                   "Camera-less scenario timed in the same run as the baseline (bench sim)")
      ->check(kExistingFile)
      ->capture_default_str();
  bench_loop_cmd->add_option("--duration", bench_loop.duration_s, "Simulated seconds")
      ->check(BenchSeconds())
      ->capture_default_str();
  bench_loop_cmd
      ->add_option("--roi", bench_loop.roi,
                   "Region of interest: auto | off (default: the scenario's estimation.roi)")
      ->check(CLI::IsMember({"auto", "off"}));
  bench_loop_cmd
      ->add_option("--rig", bench_loop.rig,
                   "Camera rig file replacing the scenario's cameras (e.g. assets/rigs/two.yaml); "
                   "its record-only cameras render every frame")
      ->check(kExistingFile);
  bench_loop_cmd->add_option("--out", bench_loop_out, "Folder for bench_loop.json");

  vfg::app::BenchSweepOptions bench_sweep;
  bench_sweep.sweep = vfg::app::SourceRoot() / "experiments" / "occlusion_sweep.yaml";
  CLI::App* bench_sweep_cmd =
      bench_cmd->add_subcommand("sweep", "Episodes per minute of a sweep with 1 and 2 workers");
  bench_sweep_cmd->add_option("--sweep", bench_sweep.sweep, "Sweep file")
      ->check(kExistingFile)
      ->capture_default_str();
  bench_sweep_cmd->add_option("--episodes", bench_sweep.episodes, "Episodes per run")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  bench_sweep_cmd->add_option("--duration", bench_sweep.duration_s, "Simulated seconds per episode")
      ->check(BenchSeconds())
      ->capture_default_str();

  vfg::app::BenchSweepCheckOptions bench_sweep_check;
  bench_sweep_check.base = vfg::app::SourceRoot() / "experiments" / "fig4.yaml";
  CLI::App* bench_sweep_check_cmd = bench_cmd->add_subcommand(
      "sweep-check", "Time to load and check a 10000-episode sweep grid and to refuse 10^6");
  bench_sweep_check_cmd->add_option("--base", bench_sweep_check.base, "Base scenario of the grid")
      ->check(kExistingFile)
      ->capture_default_str();
  bench_sweep_check_cmd
      ->add_option("--episodes", bench_sweep_check.episodes, "Episodes of the grid checked")
      ->check(CLI::Range(400, 100000))
      ->capture_default_str();

  vfg::app::BenchDatasetOptions bench_dataset;
  bench_dataset.config = vfg::app::SourceRoot() / "experiments" / "dataset.yaml";
  std::string bench_dataset_out;
  int bench_dataset_every = 0;
  CLI::App* bench_dataset_cmd = bench_cmd->add_subcommand(
      "dataset", "Dataset frames written per second (RGB, depth, masks, labels), 1 and 2 workers");
  bench_dataset_cmd->add_option("--config", bench_dataset.config, "Dataset file")
      ->check(kExistingFile)
      ->capture_default_str();
  bench_dataset_cmd->add_option("--episodes", bench_dataset.episodes, "Episodes per timing")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  bench_dataset_cmd
      ->add_option("--duration", bench_dataset.duration_s, "Simulated seconds per episode")
      ->check(BenchSeconds())
      ->capture_default_str();
  bench_dataset_cmd
      ->add_option("--every", bench_dataset_every,
                   "Write every K-th camera frame (default: the file's)")
      ->check(CLI::Range(1, 1000));
  bench_dataset_cmd->add_option("--workers", bench_dataset.workers, "Worker counts to time")
      ->delimiter(',')
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  bench_dataset_cmd->add_option("--out", bench_dataset_out, "Folder for bench_dataset.json");

  vfg::app::BenchVisionOptions bench_vision;
  const auto assets = vfg::app::SourceRoot() / "assets";
  bench_vision.camera = assets / "cameras" / "default.yaml";
  bench_vision.vision = assets / "vision" / "default.yaml";
  bench_vision.object = assets / "prism.urdf";
  bench_vision.tags = assets / "prism_tags.yaml";
  std::string bench_vision_out = bench_vision.out.string();
  CLI::App* bench_vision_cmd = bench_cmd->add_subcommand(
      "vision", "Pose accuracy, occlusion/noise/blur robustness and speed on renders");
  bench_vision_cmd->add_option("--camera", bench_vision.camera, "Camera YAML")
      ->check(kExistingFile)
      ->capture_default_str();
  bench_vision_cmd->add_option("--vision", bench_vision.vision, "Detector and gates YAML")
      ->check(kExistingFile)
      ->capture_default_str();
  bench_vision_cmd->add_option("--object", bench_vision.object, "Object URDF")
      ->check(kExistingFile)
      ->capture_default_str();
  bench_vision_cmd->add_option("--tags", bench_vision.tags, "Tag layout YAML")
      ->check(kExistingFile)
      ->capture_default_str();
  bench_vision_cmd
      ->add_option("--poses", bench_vision.poses_per_distance, "Object orientations per distance")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  bench_vision_cmd->add_option("--out", bench_vision_out, "Folder for vision.json and figures")
      ->capture_default_str();
  bench_vision_cmd->add_flag("--quiet,-q", bench_vision.quiet, "No progress lines");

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
    if (*run_cmd) {
      if (run_cmd->count("--out") > 0) run.out = run_out;
      return vfg::app::RunCommand(run);
    }
    if (*render_cmd) {
      if (render_cmd->count("--out") > 0) render.out = render_out;
      return vfg::app::RenderCommand(render);
    }
    if (*sweep_cmd) {
      if (sweep_cmd->count("--out") > 0) sweep.out = sweep_out;
      if (sweep_cmd->count("--shard") > 0) sweep.shard = sweep_shard;
      return vfg::app::SweepCommand(sweep);
    }
    if (*merge_cmd) {
      if (merge_cmd->count("--out") > 0) merge.out = merge_out;
      return vfg::app::MergeCommand(merge);
    }
    if (*status_cmd) return vfg::app::StatusCommand(status);
    if (*dataset_cmd) {
      if (dataset_cmd->count("--out") > 0) dataset.out = dataset_out;
      if (dataset_cmd->count("--shard") > 0) dataset.shard = dataset_shard;
      return vfg::app::DatasetCommand(dataset);
    }
    if (*bench_dataset_cmd) {
      if (bench_dataset_cmd->count("--out") > 0) bench_dataset.out = bench_dataset_out;
      if (bench_dataset_every > 0) bench_dataset.save_every_k_frames = bench_dataset_every;
      return vfg::app::BenchDatasetCommand(bench_dataset);
    }
    if (*bench_sweep_cmd) return vfg::app::BenchSweepCommand(bench_sweep);
    if (*bench_sweep_check_cmd) return vfg::app::BenchSweepCheckCommand(bench_sweep_check);
    if (*bench_loop_cmd) {
      if (bench_loop_cmd->count("--out") > 0) bench_loop.out = bench_loop_out;
      return vfg::app::BenchLoopCommand(bench_loop);
    }
    if (*bench_vision_cmd) {
      bench_vision.out = bench_vision_out;
      return vfg::app::BenchVisionCommand(bench_vision);
    }
    if (*bench_render_cmd) {
      if (bench_render_cmd->count("--out") > 0) bench_render.out = bench_render_out;
      return vfg::app::BenchRenderCommand(bench_render);
    }
    if (*bench_sim_cmd) {
      if (bench_sim_cmd->count("--out") > 0) bench_sim.out = bench_sim_out;
      return vfg::app::BenchSimCommand(bench_sim);
    }
  } catch (const vfg::ConfigError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const vfg::Error& e) {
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
  return 0;
}
