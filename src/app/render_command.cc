#include "app/render_command.h"

#include <fmt/format.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "app/cli.h"
#include "app/image_io.h"
#include "camera/image_noise.h"
#include "camera/render/renderer.h"
#include "camera/tag_visibility.h"
#include "core/error.h"
#include "cosim/camera_view.h"
#include "cosim/episode.h"
#include "cosim/scene_builder.h"
#include "model/kinematics.h"
#include "run/output_dir.h"
#include "run/progress.h"
#include "run/version.h"
#include "sim/simulation.h"

namespace vfg::app {

namespace {

nlohmann::json PoseJson(const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q(X.linear());
  return {{"position", {X.translation().x(), X.translation().y(), X.translation().z()}},
          {"quaternion_wxyz", {q.w(), q.x(), q.y(), q.z()}}};
}

}  // namespace

int RenderCommand(const RenderOptions& options) {
  cosim::Scenario scenario = cosim::LoadScenario(options.scenario, options.overrides);
  if (!scenario.has_camera())
    throw vfg::ConfigError(scenario.file.string(), 0, "camera",
                           "the scenario has no camera: nothing to render");
  if (!(options.at_s >= 0.0 && options.at_s <= scenario.duration_s))
    throw vfg::Error(fmt::format("--at {} is outside [0, {}] s, the duration of {}", options.at_s,
                                 scenario.duration_s, scenario.file.string()));
  const double t = options.at_s;
  cosim::Episode episode(scenario);
  const std::filesystem::path out = options.out ? *options.out
                                                : std::filesystem::path("results") / scenario.name /
                                                      fmt::format("render_{:g}s", t);
  run::StagedOutputDir staging(out, {"render", "render.json"}, options.force);
  cam::Renderer renderer(scenario.main_camera().camera);

  // Step to T (at 0 the initial state).
  run::ProgressLine progress(fmt::format("render {} at {:g} s", scenario.name, t), t,
                             !options.quiet && t >= 2.0);
  cosim::EpisodeOutputs outputs;
  outputs.progress = [&](double s) { progress.Update(s, fmt::format("t = {:.1f} s", s)); };
  episode.Reset(outputs);
  episode.StepUntil(t);
  const cosim::EpisodeSummary summary = episode.summary();
  progress.Finish();
  if (summary.status != cosim::RunStatus::kOk)
    fmt::print(stderr, "note: the run {} before {:g} s ({}); rendering its last state at {:g} s\n",
               EnumName(summary.status), t, summary.status_detail, summary.sim_time_s);

  const cosim::RenderedView r = cosim::RenderEpisodeView(episode, renderer);
  const double t_state = r.t_s;
  WritePng(staging.path() / "rgb.png", r.frame.rgb);
  WritePng(staging.path() / "depth.png", FalseColourDepth(r.frame.depth));
  WritePng(staging.path() / "mask.png", FalseColourMask(r.frame.mask));
  WritePng(staging.path() / "mask_ids.png", r.frame.mask);
  nlohmann::json tags = nlohmann::json::array();
  for (const cam::TagVisibility& v : r.tags) tags.push_back(cosim::TagVisibilityJson(v));
  nlohmann::json legend;
  for (std::uint16_t id : {0, 1, 2, 3, 4, 5, 6})
    legend[std::to_string(id)] = cosim::SceneBuilder::InstanceName(id);
  for (std::size_t k = 0; k < scenario.occluders.size(); ++k)
    legend[std::to_string(cosim::instance::kOccluderBase + k)] = scenario.occluders[k].name;
  const nlohmann::json info = {{"scenario", scenario.name},
                               {"t_s", t_state},
                               {"X_WC", PoseJson(r.X_WC)},
                               {"X_WO", PoseJson(r.X_WO)},
                               {"X_CO", PoseJson(r.X_CO)},
                               {"tags", tags},
                               {"instance_ids", legend},
                               {"gl", renderer.gl_description()},
                               {"vfgrasp_version", run::VersionString()}};
  std::ofstream(staging.path() / "render.json") << info.dump(2) << '\n';
  staging.Commit();
  if (!options.quiet)
    fmt::print("rendered {} at t = {:g} s into {}\n", scenario.name, t_state,
               staging.target().string());
  return 0;
}

namespace {

void BindRenderOptions(CLI::App* cmd, RenderOptions* o) {
  cmd->add_option("scenario", o->scenario, "Scenario YAML file (needs a camera)")
      ->required()
      ->check(ExistingFile());
  cmd->add_option("--at", o->at_s, "Simulated time to render [s], in [0, duration_s]")
      ->capture_default_str();
  cmd->add_option("--out", o->out, "Output folder (default results/<name>/render_<T>s/)");
  cmd->add_option("--set", o->overrides, "Override a scenario field (repeatable)");
  cmd->add_flag("--quiet,-q", o->quiet, "No progress display");
  cmd->add_flag("--force", o->force,
                "Replace an --out folder even if it does not hold a previous render");
}

}  // namespace

void AddRenderCommand(CLI::App& app, CommandRun* chosen) {
  AddCommand(app, "render", "Render the camera's view of a scenario at one instant",
             BindRenderOptions, RenderCommand, chosen);
}

}  // namespace vfg::app
