#pragma once
// `vfgrasp run SCENARIO.yaml [--out DIR] [--quiet]`

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "app/command.h"

namespace vfg::app {

struct RunOptions {
  std::filesystem::path scenario;
  std::optional<std::filesystem::path> out;  ///< default results/<scenario name>/
  bool quiet = false;
  bool no_video = false;  ///< skip camera.mp4
  bool force = false;     ///< replace an --out folder that is not a previous run result
  std::vector<std::string> overrides;  ///< "key.path=value" applied to the scenario
};

/// Runs one scenario and writes trace.csv, summary.json, manifest.json and plot.png.
/// Returns the process exit code: 0 ok, 1 the run diverged/dropped, 2 bad input.
int RunCommand(const RunOptions& options);

/// Registers `vfgrasp run` (its arguments bound to a RunOptions) on `app`.
void AddRunCommand(CLI::App& app, CommandRun* chosen);

}  // namespace vfg::app
