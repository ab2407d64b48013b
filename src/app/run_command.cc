#include "app/run_command.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <fstream>

#include "app/output_dir.h"
#include "app/plot.h"
#include "app/progress.h"
#include "app/version.h"
#include "cosim/episode.h"
#include "cosim/summary_json.h"

namespace vfg::app {

namespace {

void WriteJson(const std::filesystem::path& file, const nlohmann::json& j) {
  std::ofstream out(file);
  out << j.dump(2) << '\n';
  if (!out) throw vfg::Error(fmt::format("{}: cannot be written", file.string()));
}

}  // namespace

int RunCommand(const RunOptions& options) {
  // Everything that can be wrong with the input is checked before anything is written.
  const cosim::Scenario scenario = cosim::LoadScenario(options.scenario, options.overrides);
  cosim::Episode episode(scenario);
  const std::filesystem::path out =
      options.out ? *options.out : std::filesystem::path("results") / scenario.name;
  if (!options.quiet && scenario.controller.R_d_projection_residual > 0.0)
    spdlog::info("R_d projected onto SO(3) by SVD (the given matrix was {:.2e} from a rotation)",
                 scenario.controller.R_d_projection_residual);

  StagedOutputDir staging(out, {"run", "manifest.json"}, options.force);
  cosim::Trace trace(cosim::Episode::TraceColumns());
  ProgressLine progress(fmt::format("run {}", scenario.name), scenario.duration_s,
                        !options.quiet && scenario.duration_s >= 2.0);
  cosim::EpisodeOutputs outputs;
  outputs.trace = &trace;
  outputs.progress = [&](double t) { progress.Update(t, fmt::format("t = {:.1f} s", t)); };
  const bool video = scenario.camera && scenario.output.video && !options.no_video;
  if (video) outputs.video_file = staging.path() / "camera.mp4";
  const cosim::EpisodeSummary summary = episode.Run(outputs);
  progress.Finish();

  trace.WriteCsv(staging.path() / "trace.csv");
  nlohmann::json manifest = {{"vfgrasp_version", VersionString()},
                             {"command", "run"},
                             {"seed", scenario.seed},
                             {"overrides", options.overrides},
                             {"scenario", cosim::ScenarioToJson(scenario)}};
  WriteJson(staging.path() / "manifest.json", manifest);
  nlohmann::json summary_json = cosim::SummaryToJson(summary);
  summary_json["scenario"] = scenario.name;
  if (scenario.output.plot) {
    const std::string problem = RunPlotScript(
        "plot_run.py",
        {(staging.path() / "trace.csv").string(), (staging.path() / "plot.png").string(),
         scenario.name, fmt::format("{}", scenario.termination.position_tolerance_m),
         fmt::format("{}", scenario.termination.attitude_tolerance_deg)});
    summary_json["plot"] = problem.empty() ? "plot.png" : "not written: " + problem;
    if (!problem.empty()) spdlog::warn("plot not written: {}", problem);
    if (scenario.camera) {
      const std::string fig4 = RunPlotScript(
          "plot_fig4.py",
          {(staging.path() / "trace.csv").string(), (staging.path() / "fig4.png").string(),
           scenario.name, fmt::format("{}", scenario.controller.x_d.x()),
           fmt::format("{},{},{}", scenario.controller.R_d(0, 0), scenario.controller.R_d(1, 0),
                       scenario.controller.R_d(2, 0))});
      summary_json["fig4"] = fig4.empty() ? "fig4.png" : "not written: " + fig4;
      if (!fig4.empty()) spdlog::warn("fig4 not written: {}", fig4);
    }
  }
  if (video) summary_json["video"] = "camera.mp4";
  WriteJson(staging.path() / "summary.json", summary_json);
  staging.Commit();

  const bool ok = summary.status == cosim::RunStatus::kOk;
  if (!options.quiet || !ok) {
    fmt::print(
        "{}: status {}{}; grasp kept: {}; final error {:.2f} mm / {:.3f} deg; "
        "dr in [{:.2f}, {:.2f}] mm; {:.1f} s simulated in {:.1f} s ({:.1f}x real time)\n",
        scenario.name, EnumName(summary.status),
        summary.status_detail.empty() ? "" : " (" + summary.status_detail + ")",
        summary.grasp_kept ? "yes" : "no", summary.final_position_error_m * 1e3,
        summary.final_attitude_error_deg, summary.min_dr_m * 1e3, summary.max_dr_m * 1e3,
        summary.sim_time_s, summary.wall_time_s, summary.real_time_factor);
    fmt::print("results in {}\n", staging.target().string());
  }
  return ok ? 0 : 1;
}

}  // namespace vfg::app
