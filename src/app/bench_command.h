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

}  // namespace vfg::app
