#pragma once
// One scenario run written into an output folder (trace.csv, summary.json, manifest.json, the
// plots, camera.mp4), shared by `vfgrasp run` and the Python module's run(out=...).

#include <filesystem>
#include <string>
#include <vector>

#include "cosim/episode.h"

namespace vfg::run {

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

}  // namespace vfg::run
