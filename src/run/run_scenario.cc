#include "run/run_scenario.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "core/files.h"
#include "cosim/summary_json.h"
#include "run/output_dir.h"
#include "run/plot.h"
#include "run/progress.h"
#include "run/version.h"

namespace vfg::run {

namespace {

void WriteJson(const std::filesystem::path& file, const nlohmann::json& j) {
  std::ofstream out(file);
  out << j.dump(2) << '\n';
  out.close();
  if (!out) throw vfg::Error(vfg::WriteFailure(file));
}

// summary.json's links to the plots (each written by a script; a failed plot is noted).
void AddPlots(const cosim::Scenario& scenario, const std::filesystem::path& dir,
              nlohmann::json* summary_json) {
  const std::string trace = (dir / "trace.csv").string();
  const std::string problem = RunPlotScript(
      "plot_run.py", {trace, (dir / "plot.png").string(), scenario.name,
                      fmt::format("{}", scenario.termination.position_tolerance_m),
                      fmt::format("{}", scenario.termination.attitude_tolerance_deg)});
  std::error_code ignored;  // a failed script's half file (a full disk, ulimit -f) goes
  (*summary_json)["plot"] = problem.empty() ? "plot.png" : "not written: " + problem;
  if (!problem.empty()) std::filesystem::remove(dir / "plot.png", ignored);
  if (!problem.empty()) spdlog::warn("plot not written: {}", problem);
  if (!scenario.has_camera()) return;
  const Eigen::Matrix3d& R_d = scenario.controller.R_d;
  // The object's and the virtual frame's position and attitude over time with the
  // Available/Unavailable band and the control target (laid out like the paper's Fig. 4).
  const std::string timeline =
      RunPlotScript("plot_timeline.py", {trace, (dir / "timeline.png").string(), scenario.name,
                                         fmt::format("{}", scenario.controller.x_d.x()),
                                         fmt::format("{},{},{}", R_d(0, 0), R_d(1, 0), R_d(2, 0))});
  (*summary_json)["timeline"] = timeline.empty() ? "timeline.png" : "not written: " + timeline;
  if (!timeline.empty()) std::filesystem::remove(dir / "timeline.png", ignored);
  if (!timeline.empty()) spdlog::warn("timeline not written: {}", timeline);
}

}  // namespace

ScenarioRun RunScenarioInto(const cosim::Scenario& scenario, const std::filesystem::path& out,
                            const RunWriteOptions& options, cosim::EpisodePlugins plugins) {
  cosim::Episode episode(scenario, std::move(plugins));
  StagedOutputDir staging(out, {"run", "manifest.json"}, options.force);
  ScenarioRun run{{}, cosim::Trace(cosim::Episode::TraceColumns(scenario))};
  ProgressLine progress(fmt::format("run {}", scenario.name), scenario.duration_s,
                        options.progress && scenario.duration_s >= 2.0);
  cosim::EpisodeOutputs outputs;
  outputs.trace = &run.trace;
  outputs.progress = [&](double t) { progress.Update(t, fmt::format("t = {:.1f} s", t)); };
  const bool video = scenario.has_camera() && scenario.output.video && !options.no_video;
  if (video) outputs.video_file = staging.path() / "camera.mp4";
  run.summary = episode.Run(outputs);
  progress.Finish();
  if (video) CheckBelowFileSizeLimit(outputs.video_file);

  run.trace.WriteCsv(staging.path() / "trace.csv");
  const nlohmann::json manifest = {{"vfgrasp_version", VersionString()},
                                   {"command", "run"},
                                   {"seed", scenario.seed},
                                   {"overrides", options.overrides},
                                   {"scenario", cosim::ScenarioToJson(scenario)}};
  WriteJson(staging.path() / "manifest.json", manifest);
  nlohmann::json summary_json = cosim::SummaryToJson(run.summary);
  summary_json["scenario"] = scenario.name;
  if (scenario.output.plot) AddPlots(scenario, staging.path(), &summary_json);
  if (video) summary_json["video"] = "camera.mp4";
  WriteJson(staging.path() / "summary.json", summary_json);
  staging.Commit();
  return run;
}

}  // namespace vfg::run
