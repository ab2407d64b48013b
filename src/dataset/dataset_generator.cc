#include "dataset/dataset_generator.h"

#include <fmt/format.h>

#include <atomic>
#include <chrono>
#include <exception>
#include <fstream>
#include <iterator>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "camera/render/renderer.h"
#include "core/error.h"
#include "cosim/episode.h"
#include "dataset/bop_format.h"
#include "dataset/dataset_folder.h"
#include "dataset/frame_labeler.h"
#include "dataset/image_writer.h"
#include "dataset/randomization.h"
#include "dataset/scene_writer.h"
#include "model/object_model.h"
#include "sim/simulation.h"

namespace vfg::dataset {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

bool SameIntrinsics(const cam::Intrinsics& a, const cam::Intrinsics& b) {
  return a.width == b.width && a.height == b.height && a.fx == b.fx && a.fy == b.fy &&
         a.cx == b.cx && a.cy == b.cy;
}

// Shared between the workers.
struct Shared {
  Shared(const DatasetConfig& c, const fs::path& d, const GenerateOptions& o,
         const model::RigidObjectModel& m, const BopModel& b, const DatasetPlan& p,
         std::vector<int> t)
      : config(c), dir(d), options(o), object(m), bop(b), plan(p), todo(std::move(t)) {}
  const DatasetConfig& config;
  const fs::path& dir;
  const GenerateOptions& options;
  const model::RigidObjectModel& object;
  const BopModel& bop;
  const DatasetPlan& plan;
  const std::vector<int> todo;  // episode indices to run
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::mutex mutex;  // guards everything below
  std::exception_ptr error;
  std::vector<EpisodeResult> results;  // per entry of todo
  std::vector<double> sim_done;        // per episode
  std::int64_t frames = 0, truncated = 0;
  GenerationTimes times;
};

void Report(Shared* s, int episode, double sim_s, int new_frames) {
  const std::lock_guard<std::mutex> lock(s->mutex);
  s->sim_done[static_cast<std::size_t>(episode)] = sim_s;
  s->frames += new_frames;
  if (!s->options.progress) return;
  double total = 0.0;
  for (double d : s->sim_done) total += d;
  s->options.progress(total, s->frames);
}

// The rig's cameras, in order (scene_robot.json names each image's).
std::vector<std::string> CameraNames(const cosim::Scenario& scenario) {
  std::vector<std::string> names;
  for (const cosim::CameraSetup& c : scenario.cameras) names.push_back(c.name);
  return names;
}

std::int64_t TruncatedFrames(const std::vector<std::unique_ptr<FrameLabeler>>& labelers) {
  std::int64_t n = 0;
  for (const std::unique_ptr<FrameLabeler>& l : labelers) n += l->truncated_frames();
  return n;
}

// One episode into its scene: the frames of every camera of the rig (labelers[i] labels camera
// i's), in the order they complete.
EpisodeResult RunEpisode(Shared* s, const std::vector<std::unique_ptr<FrameLabeler>>& labelers,
                         ImageWriter* images, int e, GenerationTimes* times) {
  const DatasetConfig& config = s->config;
  const EpisodePlan plan = PlanEpisode(config, e);
  const cosim::Scenario scenario = cosim::LoadScenario(config.base_scenario, plan.overrides);
  bool same = scenario.cameras.size() == config.base.cameras.size();
  for (std::size_t i = 0; same && i < scenario.cameras.size(); ++i)
    same = SameIntrinsics(scenario.cameras[i].camera.intrinsics,
                          config.base.cameras[i].camera.intrinsics) &&
           scenario.cameras[i].camera.distortion.IsZero();
  if (!same)
    throw vfg::Error(fmt::format(
        "{}: episode {} changes the cameras, their intrinsics or distortion; the dataset's "
        "cameras are the base scenario's pinhole cameras",
        config.file.string(), e));
  cosim::Episode episode(scenario);
  SceneWriter writer(SceneStagingDir(s->dir, s->plan, e), config.depth_scale, images,
                     scenario.model.fingertip_links);
  const std::int64_t truncated_before = TruncatedFrames(labelers);

  // Every k-th frame from skip_first_s on is labelled and written as it completes.
  double label_s = 0.0, write_s = 0.0;
  int pending_frames = 0;
  cosim::EpisodeOutputs outputs;
  outputs.depth_and_mask = true;
  outputs.record_cameras = true;
  outputs.on_frame = [&](const cosim::CapturedFrame& f, control::ControlMode mode) {
    if (f.index % config.save_every_k_frames != 0 ||
        UsToSeconds(f.t_capture_us) < config.skip_first_s)
      return;
    auto t0 = Clock::now();
    const FrameLabels& labels = labelers[static_cast<std::size_t>(f.camera)]->Label(
        f, mode, episode.simulation().contacts());
    label_s += Since(t0);
    t0 = Clock::now();
    writer.Add(labels);
    write_s += Since(t0);
    ++pending_frames;
  };
  outputs.progress = [&](double t) {
    Report(s, e, t, pending_frames);
    pending_frames = 0;
  };
  const auto t_run = Clock::now();
  const cosim::EpisodeSummary summary = episode.Run(outputs);
  times->loop += Since(t_run) - label_s - write_s;

  EpisodeResult r;
  r.episode = e;
  r.scene_id = plan.scene_id;
  r.seed = plan.seed;
  r.base_scenario = config.base_scenario_text;
  r.overrides = plan.overrides;
  r.summary = summary;
  r.frames = writer.frames();
  r.truncated_images = TruncatedFrames(labelers) - truncated_before;
  r.save_every_k_frames = config.save_every_k_frames;
  r.cameras = CameraNames(scenario);
  const auto t_finish = Clock::now();
  writer.Finish(RecordToJson(r));
  CommitScene(s->dir, s->plan, e);
  write_s += Since(t_finish);
  Report(s, e, summary.sim_time_s, pending_frames);
  times->label += label_s;
  times->write += write_s;
  return r;
}

void Worker(Shared* s) {
  try {
    std::vector<std::unique_ptr<FrameLabeler>> labelers;
    for (const cosim::CameraSetup& camera : s->config.base.cameras)
      labelers.push_back(std::make_unique<FrameLabeler>(camera, s->object, s->bop, s->config));
    ImageWriter images(PngParams(s->config.png_compression));
    GenerationTimes times;
    std::int64_t truncated_before = 0;
    while (!s->failed) {
      const std::size_t k = s->next++;
      if (k >= s->todo.size()) break;
      EpisodeResult r = RunEpisode(s, labelers, &images, s->todo[k], &times);
      const std::lock_guard<std::mutex> lock(s->mutex);
      s->results[k] = std::move(r);
      s->truncated += TruncatedFrames(labelers) - truncated_before;
      truncated_before = TruncatedFrames(labelers);
    }
    const std::lock_guard<std::mutex> lock(s->mutex);
    s->times.loop += times.loop;
    s->times.label += times.label;
    s->times.write += times.write;
  } catch (...) {
    const std::lock_guard<std::mutex> lock(s->mutex);
    if (!s->error) s->error = std::current_exception();
    s->failed = true;
  }
}

// The manifest's fields that do not depend on the episodes (dataset_folder.h adds those).
nlohmann::json ManifestHead(const DatasetConfig& config, const model::RigidObjectModel& object,
                            const BopModel& bop, const std::string& version) {
  const OutcomeThresholds& o = config.outcome;
  return {{"format",
           "BOP scenewise (bop_toolkit docs/bop_datasets_format.md) plus vfgrasp labels "
           "(scene_tags.json, scene_pose.json, scene_robot.json, scene_episode.json)"},
          {"name", config.name},
          {"dataset_file", config.file.filename().generic_string()},
          {"base_scenario", config.base_scenario_text},
          {"seed", config.seed},
          {"split", config.split},
          {"first_scene_id", config.first_scene_id},
          {"episode_duration_s", config.EpisodeDuration()},
          {"save_every_k_frames", config.save_every_k_frames},
          {"skip_first_s", config.skip_first_s},
          {"cameras", CameraNames(config.base)},
          {"depth_scale", config.depth_scale},
          {"png_compression", config.png_compression},
          {"objects",
           nlohmann::json::array(
               {{{"obj_id", kPrismObjectId},
                 {"name", object.name},
                 {"model", fmt::format("models/obj_{:06d}.ply", kPrismObjectId)},
                 {"model_frame_origin_in_body_frame_mm", Vector(1e3 * bop.X_OM.translation())}}})},
          {"outcome_thresholds",
           {{"tag_max_translation_error_mm", o.tag_max_translation_error_mm},
            {"tag_max_rotation_error_deg", o.tag_max_rotation_error_deg},
            {"pose_max_translation_error_mm", o.pose_max_translation_error_mm},
            {"pose_max_rotation_error_deg", o.pose_max_rotation_error_deg},
            {"min_visible_fraction", o.min_visible_fraction}}},
          {"vfgrasp_version", version}};
}

// The BOP model and camera files and the dataset file itself, shared by every scene.
void WriteSharedFiles(const DatasetConfig& config, const BopModel& bop, const fs::path& dir) {
  fs::create_directories(dir / "models");
  WritePly(dir / "models" / fmt::format("obj_{:06d}.ply", kPrismObjectId), bop);
  WriteModelsInfo(dir / "models" / "models_info.json", bop);
  WriteCameraJson(dir / "camera.json", config.base.main_camera().camera.intrinsics,
                  config.depth_scale);
  std::ifstream in(config.file, std::ios::binary);
  WriteTextFile(dir / "dataset.yaml",
                std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()));
}

}  // namespace

DatasetPlan PrepareDataset(const DatasetConfig& config, const fs::path& dir,
                           const std::string& version) {
  config.Validate();
  const model::RigidObjectModel object = model::LoadObjectUrdf(config.base.model.object_urdf);
  const BopModel bop = MakeBopModel(object);
  DatasetPlan plan;
  plan.episodes = config.episodes;
  plan.split = config.split;
  plan.first_scene_id = config.first_scene_id;
  plan.manifest_head = ManifestHead(config, object, bop, version);
  PrepareDatasetFolder(dir, plan, [&](const fs::path& d) { WriteSharedFiles(config, bop, d); });
  return plan;
}

GenerationSummary GenerateDataset(const DatasetConfig& config, const fs::path& dir,
                                  const GenerateOptions& options) {
  const auto t0 = Clock::now();
  if (options.workers < 1) throw vfg::Error("dataset: --workers must be >= 1");
  const cam::CameraConfig& camera = config.base.main_camera().camera;
  const DatasetPlan plan = PrepareDataset(config, dir, options.version);
  const model::RigidObjectModel object = model::LoadObjectUrdf(config.base.model.object_urdf);
  const BopModel bop = MakeBopModel(object);

  // The shard's episodes not yet in the folder (all of them in a fresh one).
  GenerationSummary summary;
  std::vector<int> todo;
  for (int e = 0; e < config.episodes; ++e) {
    if (!options.shard.Owns(e)) continue;
    if (SceneCommitted(dir, plan, e))
      ++summary.already_there;
    else
      todo.push_back(e);
  }
  RemoveSceneLeftovers(dir, plan, options.shard);
  if (options.on_start) options.on_start(static_cast<int>(todo.size()));

  if (!todo.empty()) {
    // Mesa reads LP_NUM_THREADS once per process: let this thread's first renderer set it before
    // the workers create theirs.
    { const cam::Renderer first(camera); }
    Shared shared(config, dir, options, object, bop, plan, todo);
    shared.results.resize(todo.size());
    shared.sim_done.assign(static_cast<std::size_t>(config.episodes), 0.0);
    const int workers = std::min(options.workers, static_cast<int>(todo.size()));
    if (workers == 1) {
      Worker(&shared);
    } else {
      std::vector<std::thread> threads;
      for (int w = 0; w < workers; ++w) threads.emplace_back(Worker, &shared);
      for (std::thread& t : threads) t.join();
    }
    if (shared.error) std::rethrow_exception(shared.error);
    summary.episodes = shared.results;
    summary.frames = shared.frames;
    summary.truncated_frames = shared.truncated;
    summary.times = shared.times;
  }
  summary.complete = FinalizeDataset(dir);
  summary.wall_time_s = Since(t0);
  return summary;
}

}  // namespace vfg::dataset
