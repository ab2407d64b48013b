#include "app/bench_command.h"

#include <fmt/format.h>

#include <algorithm>
#include <nlohmann/json.hpp>
#include <thread>
#include <vector>

#include "app/bench_decompose_command.h"
#include "app/bench_result.h"
#include "app/cli.h"
#include "app/dataset_command.h"
#include "app/machine.h"
#include "app/sweep_command.h"
#include "camera/render/render_benchmark.h"
#include "camera/vision/vision_benchmark.h"
#include "core/error.h"
#include "cosim/camera_view.h"
#include "cosim/episode.h"
#include "cosim/object_tags.h"
#include "cosim/scene_builder.h"
#include "model/kinematics.h"
#include "model/object_model.h"
#include "run/output_dir.h"
#include "run/plot.h"
#include "run/version.h"
#include "sim/simulation.h"

namespace vfg::app {

namespace {
double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

const run::OutputKind kBenchSim{"bench sim", "bench_sim.json"};
const run::OutputKind kBenchRender{"bench render", "bench_render.json"};
const run::OutputKind kBenchLoop{"bench loop", "bench_loop.json"};
const run::OutputKind kBenchVision{"bench vision", "vision.json"};

// Sets a benchmark's --duration on `scenario`; one that holds no physics step times nothing.
void SetBenchDuration(double duration_s, cosim::Scenario* scenario) {
  if (!(duration_s >= scenario->physics.dt_s))
    throw vfg::Error(fmt::format(
        "--duration {} s is shorter than one physics step of scenario '{}' (dt = {} s): give at "
        "least {} s",
        duration_s, scenario->name, scenario->physics.dt_s, scenario->physics.dt_s));
  scenario->duration_s = duration_s;
}

}  // namespace

int BenchSimCommand(const BenchSimOptions& options) {
  CheckBenchOut(options.out, kBenchSim);
  cosim::Scenario scenario = cosim::LoadScenario(options.scenario);
  SetBenchDuration(options.duration_s, &scenario);
  std::vector<double> rtf, steps_per_s;
  fmt::print(
      "bench sim: {} for {:.1f} s simulated, {} repeats, dt = {} s, control {} Hz, "
      "solver {}\n",
      scenario.name, scenario.duration_s, options.repeat, scenario.physics.dt_s,
      scenario.controller.rate_hz, EnumName(scenario.physics.solver));
  std::string last_status;
  for (int r = 0; r < options.repeat; ++r) {
    cosim::Episode episode(scenario);
    const cosim::EpisodeSummary s = episode.Run();
    rtf.push_back(s.real_time_factor);
    steps_per_s.push_back(static_cast<double>(s.physics_steps) / s.wall_time_s);
    last_status = EnumName(s.status);
    fmt::print("  repeat {}: {:.0f} physics+control steps/s, real-time factor {:.2f} ({})\n", r + 1,
               steps_per_s.back(), rtf.back(), last_status);
  }
  const double med_rtf = Median(rtf), med_steps = Median(steps_per_s);
  fmt::print("median: {:.0f} steps/s, real-time factor {:.2f}x on one core ({})\n", med_steps,
             med_rtf, MachineDescription());
  if (options.out)
    WriteBenchResult(*options.out, kBenchSim, "sim",
                     {{"scenario", scenario.name},
                      {"sim_seconds_per_repeat", scenario.duration_s},
                      {"repeats", options.repeat},
                      {"dt_s", scenario.physics.dt_s},
                      {"control_rate_hz", scenario.controller.rate_hz},
                      {"median_steps_per_s", med_steps},
                      {"median_real_time_factor", med_rtf},
                      {"real_time_factors", rtf},
                      {"status", last_status}});
  return 0;
}

int BenchRenderCommand(const BenchRenderOptions& options) {
  CheckBenchOut(options.out, kBenchRender);
  cosim::Scenario scenario = cosim::LoadScenario(options.scenario, options.overrides);
  if (!scenario.has_camera())
    throw vfg::ConfigError(scenario.file.string(), 0, "camera", "the scenario has no camera");
  // The scene at t = 0 (the initial state).
  cosim::Episode episode(scenario);
  episode.Reset();
  const cosim::CameraView view = cosim::ViewOfEpisode(episode);
  const cam::Scene& scene = view.scene;
  const Eigen::Isometry3d& X_WC = view.X_WC;
  nlohmann::json results = nlohmann::json::array();
  fmt::print("bench render: {} scene ({} shapes, {} tags), {} frames per mode\n", scenario.name,
             scene.shapes.size(), scene.tags.size(), options.frames);
  for (const auto& [w, h] : {std::pair{640, 480}, std::pair{1280, 720}}) {
    // Same field of view, scaled to the resolution.
    cam::CameraConfig camera = scenario.main_camera().camera;
    const double s = static_cast<double>(w) / camera.intrinsics.width;
    camera.intrinsics.fx *= s;
    camera.intrinsics.fy *= s;
    camera.intrinsics.width = w;
    camera.intrinsics.height = h;
    camera.intrinsics.cx = (w - 1) * 0.5;
    camera.intrinsics.cy = (h - 1) * 0.5;
    // Regions of interest: squares about the object's origin as the camera sees it.
    const Eigen::Vector3d p_C = X_WC.inverse() * episode.simulation().object().X_WO.translation();
    const cv::Point centre(
        static_cast<int>(camera.intrinsics.fx * p_C.x() / p_C.z() + camera.intrinsics.cx),
        static_cast<int>(camera.intrinsics.fy * p_C.y() / p_C.z() + camera.intrinsics.cy));
    std::vector<cv::Rect> regions;
    for (int side : {8, 64, 128, 256}) {
      const cv::Rect r =
          cv::Rect(centre.x - side / 2, centre.y - side / 2, side, side) & cv::Rect(0, 0, w, h);
      if (!r.empty()) regions.push_back(r);
    }
    const cam::RenderBenchmark b =
        cam::BenchmarkRenderer(camera, scene, X_WC, options.frames, regions);
    fmt::print(
        "  {}x{}: RGB {:.0f} fps (median {:.2f} ms), RGB+depth+mask {:.0f} fps (median "
        "{:.2f} ms), {} triangles\n",
        w, h, b.rgb.fps, b.rgb.median_ms, b.rgb_depth_mask.fps, b.rgb_depth_mask.median_ms,
        b.triangles);
    nlohmann::json region_results = nlohmann::json::array();
    for (const auto& [r, rate] : b.regions) {
      fmt::print("    region {}x{} at ({}, {}): RGB {:.0f} fps (median {:.2f} ms)\n", r.width,
                 r.height, r.x, r.y, rate.fps, rate.median_ms);
      region_results.push_back({{"region", {r.x, r.y, r.width, r.height}},
                                {"rgb_fps", rate.fps},
                                {"rgb_median_ms", rate.median_ms}});
    }
    results.push_back({{"width", w},
                       {"height", h},
                       {"triangles", b.triangles},
                       {"rgb_fps", b.rgb.fps},
                       {"rgb_median_ms", b.rgb.median_ms},
                       {"rgb_depth_mask_fps", b.rgb_depth_mask.fps},
                       {"rgb_depth_mask_median_ms", b.rgb_depth_mask.median_ms},
                       {"regions", region_results},
                       {"gl", b.gl}});
  }
  fmt::print("machine: {}\n", MachineDescription());
  if (options.out)
    WriteBenchResult(
        *options.out, kBenchRender, "render",
        {{"scenario", scenario.name}, {"frames", options.frames}, {"results", results}});
  return 0;
}

namespace {

// Physics and control alone for `duration_s` of a camera-less scenario (the bench sim figure).
cosim::EpisodeSummary RunWithoutCamera(const std::filesystem::path& file, double duration_s) {
  cosim::Scenario scenario = cosim::LoadScenario(file);
  SetBenchDuration(duration_s, &scenario);
  cosim::Episode episode(scenario);
  const cosim::EpisodeSummary s = episode.Run();
  if (s.camera_frames > 0)
    throw vfg::ConfigError(file.string(), 0, "camera",
                           "the baseline must run without a camera (a controller that reads "
                           "the true pose), but it captured frames");
  return s;
}

nlohmann::json CaptureExtentsJson(const cosim::EpisodeSummary& s) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [extent, count] : s.capture_extents) j[EnumName(extent)] = count;
  return j;
}

// Each camera of the rig: name, role, frames rendered.
nlohmann::json RigFramesJson(const cosim::EpisodeSummary& s) {
  nlohmann::json out = nlohmann::json::array();
  for (const cosim::CameraStats& c : s.cameras)
    out.push_back({{"name", c.name}, {"role", EnumName(c.role)}, {"frames", c.frames}});
  return out;
}

// The loop benchmark's scenario: its --rig, --duration and --roi applied; it needs a camera.
cosim::Scenario LoopScenario(const BenchLoopOptions& options) {
  std::vector<std::string> overrides;
  if (options.rig)
    overrides.push_back("cameras=" + std::filesystem::absolute(*options.rig).string());
  cosim::Scenario scenario = cosim::LoadScenario(options.scenario, overrides);
  SetBenchDuration(options.duration_s, &scenario);
  if (!scenario.has_camera())
    throw vfg::ConfigError(scenario.file.string(), 0, "camera",
                           "the loop benchmark needs a camera");
  if (options.roi) scenario.estimation.roi.mode = *options.roi;
  return scenario;
}

// The wall time of each stage of the loop: seconds, share and time per step or frame.
void PrintLoopStages(const cosim::EpisodeSummary& s, double other) {
  const cosim::StageTimes& st = s.stage_times;
  const auto row = [&](const char* name, double t, std::int64_t count, const char* per) {
    fmt::print("  {:<9} {:7.2f} s  {:5.1f} %  {:7.3f} ms per {}\n", name, t,
               100 * t / s.wall_time_s,
               1e3 * t / static_cast<double>(std::max<std::int64_t>(1, count)), per);
  };
  row("physics", st.physics, s.physics_steps, "step");
  row("control", st.control, s.control_steps, "update");
  row("scene", st.scene, s.camera_frames, "frame");
  row("render", st.render, s.camera_frames, "frame");
  row("detect", st.detect, s.camera_frames, "frame");
  row("pose", st.pose, s.camera_frames, "frame");
  fmt::print("  other     {:7.2f} s  {:5.1f} %\n", other, 100 * other / s.wall_time_s);
}

}  // namespace

int BenchLoopCommand(const BenchLoopOptions& options) {
  CheckBenchOut(options.out, kBenchLoop);
  const cosim::Scenario scenario = LoopScenario(options);
  cosim::Episode episode(scenario);
  cosim::EpisodeOutputs outputs;
  outputs.record_cameras = true;
  const cosim::EpisodeSummary s = episode.Run(outputs);
  const cosim::StageTimes& st = s.stage_times;
  const double other = s.wall_time_s - st.physics - st.control - st.scene - st.render - st.detect -
                       st.pose - st.video;
  const cam::Intrinsics& k = scenario.main_camera().camera.intrinsics;
  fmt::print(
      "bench loop: {} for {:.1f} s simulated, {}x{} at {:g} fps, dt {} s, control {} Hz, roi {} "
      "({})\n",
      scenario.name, s.sim_time_s, k.width, k.height, scenario.main_camera().camera.timing.fps,
      scenario.physics.dt_s, scenario.controller.rate_hz, EnumName(scenario.estimation.roi.mode),
      EnumName(s.status));
  fmt::print("  real-time factor {:.2f} ({:.2f} s wall, {} frames)\n", s.real_time_factor,
             s.wall_time_s, s.camera_frames);
  if (s.cameras.size() > 1) {
    fmt::print("  rig:");
    for (const cosim::CameraStats& c : s.cameras)
      fmt::print(" {} ({}, {} frames)", c.name, EnumName(c.role), c.frames);
    fmt::print("\n");
  }
  PrintLoopStages(s, other);
  const std::int64_t regions = s.capture_extents.contains(cosim::CaptureExtent::kRegion)
                                   ? s.capture_extents.at(cosim::CaptureExtent::kRegion)
                                   : 0;
  const double region_fraction =
      regions > 0 ? static_cast<double>(s.region_pixels) / (regions * k.width * k.height) : 0.0;
  fmt::print("  frames:  ");
  for (const auto& [extent, count] : s.capture_extents)
    fmt::print(" {} {}", EnumName(extent), count);
  fmt::print("; regions {:.1f} % of the image on average\n", 100 * region_fraction);

  const cosim::EpisodeSummary sim = RunWithoutCamera(options.sim_scenario, options.duration_s);
  const double ratio = s.real_time_factor / sim.real_time_factor;
  fmt::print("  without camera ({}): real-time factor {:.2f}; loop / without = {:.3f}\n",
             options.sim_scenario.filename().string(), sim.real_time_factor, ratio);
  fmt::print("machine: {}\n", MachineDescription());
  if (options.out)
    WriteBenchResult(*options.out, kBenchLoop, "loop",
                     {{"scenario", scenario.name},
                      {"roi", EnumName(scenario.estimation.roi.mode)},
                      {"sim_time_s", s.sim_time_s},
                      {"wall_time_s", s.wall_time_s},
                      {"real_time_factor", s.real_time_factor},
                      {"camera_frames", s.camera_frames},
                      {"rig", options.rig ? options.rig->string() : ""},
                      {"rig_frames", RigFramesJson(s)},
                      {"capture_extents", CaptureExtentsJson(s)},
                      {"mean_region_fraction", region_fraction},
                      {"stage_wall_time_s",
                       {{"physics", st.physics},
                        {"control", st.control},
                        {"scene", st.scene},
                        {"render", st.render},
                        {"detect", st.detect},
                        {"pose", st.pose},
                        {"other", other}}},
                      {"without_camera",
                       {{"scenario", options.sim_scenario.string()},
                        {"real_time_factor", sim.real_time_factor}}},
                      {"loop_over_without_camera", ratio}});
  return 0;
}

int BenchVisionCommand(const BenchVisionOptions& options) {
  CheckBenchOut(options.out, kBenchVision);
  const cam::CameraConfig camera = cam::LoadCameraConfig(options.camera);
  const cam::VisionConfig vision = cam::VisionConfig::LoadFile(options.vision);
  const model::RigidObjectModel object = model::LoadObjectUrdf(options.object);
  const cam::TagLayout tags = cosim::TagsInBodyFrame(object, cam::LoadTagLayout(options.tags));
  cam::VisionBenchmarkConfig config;
  config.poses_per_distance = options.poses_per_distance;
  config.Validate();

  // The tagged prism alone at X_CO, lit from the camera (the benchmark's poses face any way).
  const auto mesh = cosim::RenderMesh(object.mesh);
  cam::Renderer renderer(camera);
  cam::RenderedFrame frame;
  cam::Scene scene;
  const cam::BenchmarkImageSource source = [&](const Eigen::Isometry3d& X_CO) -> cv::Mat {
    scene.shapes.clear();
    scene.tags.clear();
    scene.background_rgb = Eigen::Vector3f(0.25f, 0.25f, 0.27f);
    scene.light.frame = cam::DirectionalLight::Frame::kCamera;
    scene.light.direction = Eigen::Vector3d(0.3, 0.4, 1.0);
    cam::Material m;
    m.rgb = object.rgba.head<3>().cast<float>();
    scene.shapes.push_back(cam::SceneShape::MeshShape(mesh, X_CO, m, 1));
    for (const cam::TagPlacement& t : tags.tags) {
      cam::SceneTag tag;
      tag.tag_id = t.id;
      tag.size_m = t.size_m;
      tag.X_WT = X_CO * t.X_OT;
      scene.tags.push_back(tag);
    }
    renderer.Render(scene, Eigen::Isometry3d::Identity(), cam::RenderOutputs::kRgb, &frame);
    return frame.rgb.clone();
  };
  const cam::VisionBenchmarkResult r =
      cam::RunVisionBenchmark(config, vision, camera, tags, source, [&](const std::string& line) {
        if (!options.quiet) fmt::print(stderr, "{}\n", line);
      });

  nlohmann::json figures = cam::ToJson(r);
  figures["camera"] = options.camera.string();
  figures["vision"] = options.vision.string();
  const auto plots = [](const std::filesystem::path& dir) {
    const std::string problem = run::RunPlotScript(
        "plot_vision_benchmark.py", {dir.string(), "renders=" + (dir / "vision.json").string()});
    if (!problem.empty()) fmt::print(stderr, "warning: figures not written: {}\n", problem);
  };
  const std::filesystem::path target =
      WriteBenchResult(options.out, kBenchVision, "", std::move(figures), plots);
  fmt::print("bench vision ({} images, {}):\n", r.clean.images, MachineDescription());
  fmt::print(
      "  clean: median {:.2f} mm / {:.3f} deg, p95 {:.2f} mm / {:.3f} deg, {} of {} measured\n",
      r.clean.median_translation_mm, r.clean.median_rotation_deg, r.clean.p95_translation_mm,
      r.clean.p95_rotation_deg, r.clean.accepted, r.clean.images);
  fmt::print("  false-accept rate under occlusion: {:.4f} (tag alone), {:.4f} (all tags)\n",
             r.false_accept_rate, r.false_accept_rate_all_tags);
  fmt::print("  detect + pose: median {:.2f} ms (detect {:.2f}, pose {:.2f}), p95 {:.2f} ms\n",
             r.median_detect_and_pose_ms, r.median_detect_ms, r.median_pose_ms,
             r.p95_detect_and_pose_ms);
  fmt::print("  results in {}\n", target.string());
  return 0;
}

namespace {

void BindBenchSimOptions(CLI::App* cmd, BenchSimOptions* o) {
  cmd->add_option("--scenario", o->scenario, "Scenario to time")
      ->check(ExistingFile())
      ->capture_default_str();
  cmd->add_option("--duration", o->duration_s, "Simulated seconds per repeat")
      ->check(BenchSeconds())
      ->capture_default_str();
  cmd->add_option("--repeat", o->repeat, "Repeats (the median is reported)")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  cmd->add_option("--out", o->out, "Folder for bench_sim.json");
}

void BindBenchRenderOptions(CLI::App* cmd, BenchRenderOptions* o) {
  cmd->add_option("--scenario", o->scenario, "Scenario with a camera")
      ->check(ExistingFile())
      ->capture_default_str();
  cmd->add_option("--frames", o->frames, "Frames timed per mode")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  cmd->add_option("--set", o->overrides,
                  "Override a scenario field, e.g. --set scene.shadows=true (repeatable)");
  cmd->add_option("--out", o->out, "Folder for bench_render.json");
}

void BindBenchLoopOptions(CLI::App* cmd, BenchLoopOptions* o) {
  cmd->add_option("--scenario", o->scenario, "Scenario with a camera")
      ->check(ExistingFile())
      ->capture_default_str();
  cmd->add_option("--sim-scenario", o->sim_scenario,
                  "Camera-less scenario timed in the same run as the baseline (bench sim)")
      ->check(ExistingFile())
      ->capture_default_str();
  cmd->add_option("--duration", o->duration_s, "Simulated seconds")
      ->check(BenchSeconds())
      ->capture_default_str();
  AddEnumOption(cmd, "--roi", &o->roi,
                "Region of interest: auto | off (default: the scenario's estimation.roi)");
  cmd->add_option("--rig", o->rig,
                  "Camera rig file replacing the scenario's cameras (e.g. assets/rigs/two.yaml); "
                  "its record-only cameras render every frame")
      ->check(ExistingFile());
  cmd->add_option("--out", o->out, "Folder for bench_loop.json");
}

void BindBenchVisionOptions(CLI::App* cmd, BenchVisionOptions* o) {
  cmd->add_option("--camera", o->camera, "Camera YAML")
      ->check(ExistingFile())
      ->capture_default_str();
  cmd->add_option("--vision", o->vision, "Detector and gates YAML")
      ->check(ExistingFile())
      ->capture_default_str();
  cmd->add_option("--object", o->object, "Object URDF")
      ->check(ExistingFile())
      ->capture_default_str();
  cmd->add_option("--tags", o->tags, "Tag layout YAML")
      ->check(ExistingFile())
      ->capture_default_str();
  cmd->add_option("--poses", o->poses_per_distance, "Object orientations per distance")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  cmd->add_option("--out", o->out, "Folder for vision.json and figures")->capture_default_str();
  cmd->add_flag("--quiet,-q", o->quiet, "No progress lines");
}

}  // namespace

void AddBenchCommands(CLI::App& app, CommandRun* chosen) {
  CLI::App* bench = app.add_subcommand("bench", "Benchmarks that print their figures");
  bench->require_subcommand(1);
  AddCommand(*bench, "sim", "Physics + control steps per second and real-time factor",
             BindBenchSimOptions, BenchSimCommand, chosen);
  AddCommand(*bench, "render",
             "Frames per second of the camera's view of a scenario (640x480, 1280x720)",
             BindBenchRenderOptions, BenchRenderCommand, chosen);
  AddCommand(*bench, "loop", "Real-time factor of the closed vision loop, split by stage",
             BindBenchLoopOptions, BenchLoopCommand, chosen);
  AddBenchSweepCommand(*bench, chosen);
  AddBenchSweepCheckCommand(*bench, chosen);
  AddBenchDatasetCommand(*bench, chosen);
  AddCommand(*bench, "vision",
             "Pose accuracy, occlusion/noise/blur robustness and speed on renders",
             BindBenchVisionOptions, BenchVisionCommand, chosen);
  AddBenchDecomposeCommand(*bench, chosen);
}

}  // namespace vfg::app
