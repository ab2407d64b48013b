#pragma once
// `vfgrasp bench sim [--scenario FILE] [--duration S] [--repeat N] [--out DIR]`

#include <filesystem>
#include <optional>

namespace vfg::app {

struct BenchSimOptions {
  std::filesystem::path scenario;  ///< default experiments/paper_ground_truth.yaml
  double duration_s = 10.0;
  int repeat = 3;
  std::optional<std::filesystem::path> out;  ///< writes bench_sim.json there
};

/// Times the physics + control loop of a scenario (no trace, no plots) and prints steps/s and
/// the real-time factor (median of the repeats). Returns the exit code.
int BenchSimCommand(const BenchSimOptions& options);

struct BenchRenderOptions {
  std::filesystem::path scenario;  ///< default experiments/paper_ground_truth.yaml (needs a camera)
  int frames = 300;
  std::optional<std::filesystem::path> out;  ///< writes bench_render.json there
};

/// Frames per second of the scenario's scene at t = 0 through its camera, at 640x480 and
/// 1280x720 (intrinsics scaled), RGB only and RGB + depth + mask.
int BenchRenderCommand(const BenchRenderOptions& options);

}  // namespace vfg::app
