#include "app/run_command.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "app/cli.h"
#include "cosim/scenario.h"
#include "run/output_dir.h"
#include "run/run_scenario.h"

namespace vfg::app {

int RunCommand(const RunOptions& options) {
  // Everything that can be wrong with the input is checked before anything is written.
  const cosim::Scenario scenario = cosim::LoadScenario(options.scenario, options.overrides);
  const std::filesystem::path out =
      options.out ? *options.out : std::filesystem::path("results") / scenario.name;
  if (!options.quiet && scenario.controller.R_d.residual > 0.0)
    spdlog::info("R_d projected onto SO(3) by SVD (the given matrix was {:.2e} from a rotation)",
                 scenario.controller.R_d.residual);
  const run::ScenarioRun result = run::RunScenarioInto(
      scenario, out, {!options.quiet, options.no_video, options.force, options.overrides});
  const cosim::EpisodeSummary& summary = result.summary;

  const bool ok = summary.status == cosim::RunStatus::kOk;
  if (!options.quiet) {  // quiet is quiet: the status is in the exit code and summary.json
    fmt::print(
        "{}: status {}{}; grasp kept: {}; final error {:.2f} mm / {:.3f} deg; "
        "dr in [{:.2f}, {:.2f}] mm; {:.1f} s simulated in {:.1f} s ({:.1f}x real time)\n",
        scenario.name, EnumName(summary.status),
        summary.status_detail.empty() ? "" : " (" + summary.status_detail + ")",
        summary.grasp_kept ? "yes" : "no", summary.final_position_error_m * 1e3,
        summary.final_attitude_error_deg, summary.min_dr_m * 1e3, summary.max_dr_m * 1e3,
        summary.sim_time_s, summary.wall_time_s, summary.real_time_factor);
    fmt::print("results in {}\n", run::NormalizeOutputPath(out).string());
  }
  return ok ? 0 : 1;
}

namespace {

void BindRunOptions(CLI::App* cmd, RunOptions* o) {
  cmd->add_option("scenario", o->scenario, "Scenario YAML file")->required()->check(ExistingFile());
  cmd->add_option("--out", o->out, "Output folder (default results/<scenario name>/)");
  cmd->add_flag("--quiet,-q", o->quiet, "No progress display or final report");
  cmd->add_flag("--no-video", o->no_video, "Do not write camera.mp4");
  cmd->add_flag("--force", o->force,
                "Replace an --out folder even if it does not hold a previous run result");
  cmd->add_option("--set", o->overrides,
                  "Override a scenario field, e.g. --set controller.finger_damping_scale=7 "
                  "(repeatable)");
}

}  // namespace

void AddRunCommand(CLI::App& app, CommandRun* chosen) {
  AddCommand(app, "run", "Run one scenario and write its results", BindRunOptions, RunCommand,
             chosen);
}

}  // namespace vfg::app
