#pragma once
// `vfgrasp run SCENARIO.yaml [--out DIR] [--quiet]`

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "cosim/episode.h"

namespace vfg::app {

struct RunOptions {
  std::filesystem::path scenario;
  std::optional<std::filesystem::path> out;  ///< default results/<scenario name>/
  bool quiet = false;
  bool no_video = false;  ///< skip camera.mp4
  bool force = false;     ///< replace an --out folder that is not a previous run result
  std::vector<std::string> overrides;  ///< "key.path=value" applied to the scenario
};

/// How a loaded scenario's run is written.
struct RunWriteOptions {
  bool progress = true;                ///< a progress line on the terminal (long runs)
  bool no_video = false;               ///< skip camera.mp4
  bool force = false;                  ///< replace an out folder that is not a previous run result
  std::vector<std::string> overrides;  ///< recorded in manifest.json
};

/// A finished run: its summary and its trace.
struct ScenarioRun {
  cosim::EpisodeSummary summary;
  cosim::Trace trace;
};

/// Runs `scenario` (with `plugins`, if any) and writes trace.csv, summary.json, manifest.json,
/// the plots and camera.mp4 into `out`, staged: nothing is left there if anything throws.
ScenarioRun RunScenarioInto(const cosim::Scenario& scenario, const std::filesystem::path& out,
                            const RunWriteOptions& options, cosim::EpisodePlugins plugins = {});

/// Runs one scenario and writes trace.csv, summary.json, manifest.json and plot.png.
/// Returns the process exit code: 0 ok, 1 the run diverged/dropped, 2 bad input.
int RunCommand(const RunOptions& options);

}  // namespace vfg::app
