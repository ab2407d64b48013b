#pragma once
// `vfgrasp bench sim [--scenario FILE] [--duration S] [--repeat N] [--out DIR]`, `bench render`,
// `bench loop` and `bench vision`.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "app/command.h"
#include "cosim/roi_planner.h"
#include "run/plot.h"

namespace vfg::app {

struct BenchSimOptions {
  std::filesystem::path scenario = run::SourceRoot() / "experiments" / "paper_ground_truth.yaml";
  double duration_s = 10.0;
  int repeat = 3;
  std::optional<std::filesystem::path> out;  ///< writes bench_sim.json there
};

/// Times the physics + control loop of a scenario (no trace, no plots) and prints steps/s and
/// the real-time factor (median of the repeats). Returns the exit code.
int BenchSimCommand(const BenchSimOptions& options);

struct BenchRenderOptions {
  /// Needs a camera.
  std::filesystem::path scenario = run::SourceRoot() / "experiments" / "paper_ground_truth.yaml";
  std::vector<std::string> overrides;  ///< --set KEY=VALUE on the scenario (e.g. its lights)
  int frames = 300;
  std::optional<std::filesystem::path> out;  ///< writes bench_render.json there
};

/// Frames per second of the scenario's scene at t = 0 through its camera, at 640x480 and
/// 1280x720 (intrinsics scaled), RGB only and RGB + depth + mask.
int BenchRenderCommand(const BenchRenderOptions& options);

struct BenchLoopOptions {
  std::filesystem::path scenario = run::SourceRoot() / "experiments" / "fig4.yaml";
  /// The camera-less baseline timed in the same run.
  std::filesystem::path sim_scenario =
      run::SourceRoot() / "experiments" / "paper_ground_truth.yaml";
  double duration_s = 20.0;
  std::optional<cosim::RoiMode> roi;  ///< replaces estimation.roi.mode; none: the scenario's
  /// A camera rig file (assets/rigs/) replacing the scenario's cameras; its record-only cameras
  /// render every frame too (as for a video), so their cost is in the figure.
  std::optional<std::filesystem::path> rig;
  std::optional<std::filesystem::path> out;  ///< writes bench_loop.json there
};

/// Real-time factor of the whole closed loop (physics, camera render, detection, pose, control;
/// no trace or video), the wall time of each stage and the frames captured as regions of
/// interest; then the same duration of `sim_scenario` (physics and control only, the `bench sim`
/// figure) and the ratio of the two, which the machine's speed of the hour cancels out of.
int BenchLoopCommand(const BenchLoopOptions& options);

struct BenchVisionOptions {
  std::filesystem::path camera = run::SourceRoot() / "assets" / "cameras" / "default.yaml";
  std::filesystem::path vision = run::SourceRoot() / "assets" / "vision" / "default.yaml";
  std::filesystem::path object = run::SourceRoot() / "assets" / "prism.urdf";
  std::filesystem::path tags = run::SourceRoot() / "assets" / "prism_tags.yaml";
  int poses_per_distance = 30;
  std::filesystem::path out = "results/bench_vision";  ///< vision.json and figures
  bool quiet = false;
};

/// Accuracy, robustness (occlusion, image border, noise, blur) and speed of the vision pipeline
/// on OSMesa renders of the tagged prism with ground truth; writes vision.json and plots.
int BenchVisionCommand(const BenchVisionOptions& options);

/// Registers `vfgrasp bench` and its subcommands (sim, render, loop, sweep, sweep-check, dataset,
/// vision, decompose; each bound to its options struct) on `app`.
void AddBenchCommands(CLI::App& app, CommandRun* chosen);

}  // namespace vfg::app
