#include "cosim/episode.h"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <limits>

#include "control/controller_registry.h"
#include "core/error.h"
#include "core/rotation.h"
#include "cosim/camera_video.h"
#include "cosim/object_tags.h"
#include "cosim/scene_builder.h"
#include "cosim/trace_row.h"
#include "model/kinematics.h"
#include "sim/simulation.h"

namespace vfg::cosim {
namespace {

using Clock = std::chrono::steady_clock;
constexpr double kMaxAllowedDr = 0.03;  // grasp_kept needs 0 < dr < 3 cm throughout
const double kNaN = std::numeric_limits<double>::quiet_NaN();

double Since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace

// Everything one run changes (made by Reset).
struct Episode::Loop {
  Loop(const Episode& e, const EpisodeOutputs& out)
      : outputs(out),
        entry(e.plugins_.controller ? *e.plugins_.controller
                                    : *control::FindController(e.scenario_.controller.variant)),
        context(e.scenario_.controller.Context(e.hand_)),
        controller(entry.make(context)),
        kin(e.hand_),
        lost_since(e.hand_.fingertips.size(), -1) {}

  EpisodeOutputs outputs;
  control::ControllerEntry entry;
  control::ControllerContext context;
  std::unique_ptr<control::Controller> controller;
  std::unique_ptr<SceneBuilder> scenes;
  std::vector<std::unique_ptr<CameraRig>> rigs;  // per camera of the rig (null: not run)
  std::unique_ptr<CameraVideo> video;
  std::unique_ptr<MeasurementGate> gate;
  std::vector<std::string> trace_cameras;  // cameras with cam_NAME_* trace columns
  model::KinematicsData kin;
  control::ControllerState state;
  control::ControlOutput out;
  bool available = false;

  int steps_per_control = 1;
  long long controls_per_trace = 1;
  TimeUs t_end = 0;
  std::vector<TimeUs> lost_since;
  long long step = 0;
  bool done = false;
  double last_out_of_tolerance = 0.0;
  TimeUs last_logged_us = -1;
  Clock::time_point wall_start, last_progress;
  OutageTracker outages;
  EpisodeSummary s;
};

namespace {

// The cameras with columns of their own in the trace: the estimating ones of a rig of two or
// more.
std::vector<std::string> TraceCameras(const Scenario& scenario) {
  std::vector<std::string> names;
  for (const CameraSetup* c : scenario.estimating_cameras()) names.push_back(c->name);
  return names.size() > 1 ? names : std::vector<std::string>();
}

}  // namespace

std::vector<std::string> Episode::TraceColumns(const Scenario& scenario) {
  return TraceColumnNames(TraceCameras(scenario));
}

Episode::Episode(const Scenario& scenario, EpisodePlugins plugins)
    : scenario_((scenario.Validate(), scenario)),
      plugins_(std::move(plugins)),
      hand_(model::LoadHandArmUrdf(scenario.model.hand_arm_urdf, scenario.model.joint_order,
                                   scenario.model.fingertip_links)),
      object_(model::LoadObjectUrdf(scenario.model.object_urdf)),
      sim_(std::make_unique<sim::Simulation>(hand_, object_, scenario.physics)) {
  // The tag files are in the mesh file's frame; the episode works in the body frame.
  for (CameraSetup& camera : scenario_.cameras)
    camera.tags = TagsInBodyFrame(object_, std::move(camera.tags));
  for (const CameraSetup& camera : scenario.cameras) {
    const std::string& link = camera.camera.mount.link;
    camera_mount_bodies_.push_back(link.empty() ? -1 : hand_.BodyIndex(link));
    if (camera_mount_bodies_.back() < 0 && !link.empty()) {
      const vfg::ConfigPlace& place = camera.mount_link_place;
      const std::string reason = fmt::format(
          "camera mount link '{}'{} is not a moving link of {}", link,
          place.key.ends_with(".link")
              ? ""
              : fmt::format(" (given by the camera file {})", camera.model_file.string()),
          scenario.model.hand_arm_urdf.string());
      if (place.file.empty()) throw vfg::Error(reason);  // a camera built in code
      throw place.Error(reason);
    }
  }
  // A controller given in code must get its pose, as Scenario::Check asks of the variant.
  if (const std::optional<control::ControllerEntry>& c = plugins_.controller)
    if (const std::string problem = PoseSourceProblem(scenario_, c->name, c->pose_source);
        !problem.empty())
      throw vfg::ConfigError(scenario_.file.string(), 0, "controller", problem);
}

int Episode::camera_mount_body(int camera) const {
  return camera >= 0 && camera < static_cast<int>(camera_mount_bodies_.size())
             ? camera_mount_bodies_[static_cast<std::size_t>(camera)]
             : -1;
}

Episode::~Episode() = default;

const Episode::Loop& Episode::loop() const {
  if (!loop_) throw vfg::Error("Episode: call Reset() (or Run()) before stepping or reading");
  return *loop_;
}

void Episode::Reset(const EpisodeOutputs& outputs) {
  const Scenario& sc = scenario_;
  sim::ObjectState object0;
  object0.X_WO.linear() = sc.initial.object_rotation;
  object0.X_WO.translation() = sc.initial.object_position;
  sim_->Reset(sc.initial.q, Eigen::VectorXd::Zero(hand_.num_dofs()), object0);

  loop_ = std::make_unique<Loop>(*this, outputs);
  Loop& l = *loop_;
  l.wall_start = l.last_progress = Clock::now();
  // A controller that reads the true pose needs no camera: it runs only for its frames.
  const bool reads_truth = l.entry.pose_source == control::PoseSource::kTruth;
  MakeCameras(outputs, reads_truth);
  std::vector<CameraRig*> estimating;
  for (const std::unique_ptr<CameraRig>& rig : l.rigs)
    if (rig && rig->estimates()) estimating.push_back(rig.get());
  l.gate = std::make_unique<MeasurementGate>(sc, estimating, reads_truth);
  l.trace_cameras = TraceCameras(sc);
  l.steps_per_control =
      static_cast<int>(std::lround(1.0 / (sc.controller.rate_hz * sc.physics.dt_s)));
  l.controls_per_trace =
      std::max(1LL, std::llround(sc.controller.rate_hz / sc.output.trace_rate_hz));
  l.t_end = SecondsToUs(sc.duration_s);
  l.s.controller = l.entry.name;
  l.s.min_dr_m = std::numeric_limits<double>::infinity();
  l.s.max_dr_m = -std::numeric_limits<double>::infinity();
}

// The cameras that run: estimating ones when the controller needs them, all for frames.
void Episode::MakeCameras(const EpisodeOutputs& outputs, bool reads_truth) {
  const Scenario& sc = scenario_;
  Loop& l = *loop_;
  // Videos and frame callbacks need whole images, each when its capture completes.
  const bool whole_images = !outputs.video_file.empty() || static_cast<bool>(outputs.on_frame);
  const bool records = whole_images || outputs.record_cameras;
  l.rigs.resize(sc.cameras.size());
  const EstimatorEntry* estimator = nullptr;
  for (std::size_t i = 0; i < sc.cameras.size(); ++i) {
    const CameraSetup& camera = sc.cameras[i];
    const bool estimates = camera.role == CameraRole::kEstimate;
    CameraStats stats;
    stats.name = camera.name;
    stats.role = camera.role;
    l.s.cameras.push_back(stats);
    if (!(estimates ? !reads_truth || records : records)) continue;
    if (!l.scenes) l.scenes = std::make_unique<SceneBuilder>(hand_, object_, camera.tags, sc.look);
    std::unique_ptr<Estimator> made;
    if (estimates) {
      if (!estimator)
        estimator =
            plugins_.estimator ? &*plugins_.estimator : &EstimatorNamed(sc.estimation.estimator);
      made = estimator->make(EstimatorContext{camera, sc.estimation.vision.value});
    }
    const bool overlap = sc.estimation.overlap_camera && !whole_images && estimator &&
                         estimator->may_run_on_another_thread;
    l.rigs[i] = std::make_unique<CameraRig>(
        CameraViewpoint{*l.scenes, camera, camera_mount_bodies_[i]}, std::move(made),
        CameraRigOptions{.camera = static_cast<int>(i),
                         .keep_depth_mask = outputs.depth_and_mask,
                         .roi = sc.estimation.roi,
                         .whole_images = whole_images || outputs.whole_images || !estimates,
                         .overlap = overlap});
  }
  if (!outputs.video_file.empty() && l.scenes) {
    std::vector<bool> shown;
    for (const std::unique_ptr<CameraRig>& rig : l.rigs) shown.push_back(rig != nullptr);
    l.video = std::make_unique<CameraVideo>(outputs.video_file, sc.cameras, shown);
  }
}

bool Episode::Step() {
  if (loop().done) return false;
  Loop& l = *loop_;
  const TimeUs t = sim_->time_us();
  CaptureStage(t);
  if (l.step % l.steps_per_control == 0 && !ControlStage(t)) return End();
  if (t >= l.t_end) return End();
  PhysicsStage();
  if (!HealthStage()) return End();
  ProgressStage();
  return true;
}

bool Episode::StepUntil(double t_s) {
  const TimeUs t = SecondsToUs(t_s);
  bool running = !loop().done;
  while (running && sim_->time_us() < t) running = Step();
  return running;
}

void Episode::Abort(const std::string& detail) {
  if (loop().done) return;
  loop_->s.status = RunStatus::kError;
  loop_->s.status_detail = detail;
  End();
}

EpisodeSummary Episode::Run(const EpisodeOutputs& outputs) {
  Reset(outputs);
  while (Step()) {
  }
  return summary();
}

// 1 The camera sees the state at t (renders and estimates when an exposure completes).
void Episode::CaptureStage(TimeUs t) {
  Loop& l = *loop_;
  for (std::size_t i = 0; i < l.rigs.size(); ++i)
    if (l.rigs[i] && l.rigs[i]->Observe(t, sim_->q(), sim_->object().X_WO, scenario_.occluders))
      CountFrame(i);
  if (l.video) l.video->Flush();
}

void Episode::CountFrame(std::size_t i) {
  Loop& l = *loop_;
  const CapturedFrame& f = l.rigs[i]->last_frame();
  CameraStats& c = l.s.cameras[i];
  ++c.frames;
  if (l.rigs[i]->estimates()) {
    ++l.s.camera_frames;
    ++l.s.capture_extents[f.extent];
    if (f.extent == CaptureExtent::kRegion) l.s.region_pixels += f.image.region.area();
    if (cam::Measurement(f.result)) {
      ++l.s.valid_frames;
      ++c.valid_frames;
    } else {
      const cam::UnavailableReason reason = std::get<cam::Unavailable>(f.result).reason;
      ++l.s.unavailable_reasons[reason];
      ++c.unavailable_reasons[reason];
    }
  }
  const auto tv = Clock::now();
  if (l.video) l.video->Add(f, l.state.mode, Frusta(i));
  if (l.outputs.on_frame) l.outputs.on_frame(f, l.state.mode);
  l.s.stage_times.video += Since(tv);
}

// The estimating cameras' view frusta for camera i's video tile, if it draws them.
std::vector<CameraFrustum> Episode::Frusta(std::size_t i) const {
  const Loop& l = *loop_;
  std::vector<CameraFrustum> frusta;
  if (!scenario_.cameras[i].frusta) return frusta;
  for (std::size_t j = 0; j < l.rigs.size(); ++j)
    if (j != i && l.rigs[j] && l.rigs[j]->estimates() && l.rigs[j]->timings().frames > 0)
      frusta.push_back({scenario_.cameras[j].name, l.rigs[j]->last_frame().X_WC,
                        scenario_.cameras[j].camera.intrinsics});
  return frusta;
}

// 2 The pose the controller gets at t, if available.
std::optional<control::PoseMeasurement> Episode::EstimateStage(TimeUs t) {
  Loop& l = *loop_;
  model::ComputeKinematics(hand_, sim_->q(), &l.kin);
  std::optional<control::PoseMeasurement> pose = l.gate->At(t, sim_->object(), l.kin);
  l.available = pose.has_value();
  return pose;
}

// 3 A control update (zero-order hold until the next); false when the torque is not finite.
bool Episode::ControlStage(TimeUs t) {
  Loop& l = *loop_;
  const auto t0 = Clock::now();
  const std::optional<control::PoseMeasurement> pose = EstimateStage(t);
  const control::ControllerState before = l.state;
  l.out = l.controller->Compute({UsToSeconds(t), sim_->q(), l.kin, sim_->qd(), pose}, &l.state);
  if (control::IsObjectVirtualSwitch(before.mode, l.state.mode)) ProbeSwitch(before, l.out);
  l.s.stage_times.control += Since(t0);

  const sim::ObjectState& o = sim_->object();
  const double pe = (o.X_WO.translation() - scenario_.controller.x_d).norm();
  const double ae = Degrees(RotationDistance(o.X_WO.linear(), scenario_.controller.R_d.rotation));
  l.outages.Update(UsToSeconds(t), l.available, pe);
  if (l.s.control_steps % l.controls_per_trace == 0) TraceStage();
  ++l.s.control_steps;
  if (!l.out.torques.u.allFinite()) {
    l.s.status = RunStatus::kDiverged;
    l.s.status_detail = "control torque is not finite";
    return false;
  }
  sim_->SetJointTorques(l.out.torques.u);
  const Termination& term = scenario_.termination;
  if (pe > term.position_tolerance_m || ae > term.attitude_tolerance_deg)
    l.last_out_of_tolerance = UsToSeconds(t);
  return true;
}

// The torque jump at an object <-> virtual-frame switch: the other mode's torque, same state.
void Episode::ProbeSwitch(const control::ControllerState& before,
                          const control::ControlOutput& out) {
  Loop& l = *loop_;
  const bool loss = before.mode == control::ControlMode::kObject;
  control::ControllerState alt_state = before;
  const std::optional<control::PoseMeasurement> old_input =
      loss ? before.last : std::optional<control::PoseMeasurement>();
  const control::ControlOutput alt = l.controller->Compute(
      {UsToSeconds(sim_->time_us()), sim_->q(), l.kin, sim_->qd(), old_input, true}, &alt_state);
  l.outages.RecordSwitch(loss, (out.torques.u - alt.torques.u).norm() / alt.torques.u.norm());
}

// 4 One physics step.
void Episode::PhysicsStage() {
  const auto tp = Clock::now();
  sim_->Step();
  loop_->s.stage_times.physics += Since(tp);
  ++loop_->step;
}

// 5 Health of the state and of each contact; false ends the run.
bool Episode::HealthStage() {
  EpisodeSummary& s = loop_->s;
  const sim::ObjectState& o = sim_->object();
  const double t_s = UsToSeconds(sim_->time_us());
  if (!o.X_WO.matrix().allFinite() || !sim_->q().allFinite() || !sim_->qd().allFinite()) {
    s.status = RunStatus::kDiverged;
    s.status_detail = fmt::format("state is not finite at t = {:.4f} s", t_s);
    return false;
  }
  if (const std::string blown = BlownUp(scenario_.termination, o, sim_->qd()); !blown.empty()) {
    s.status = RunStatus::kDiverged;
    s.status_detail = fmt::format("{} at t = {:.4f} s", blown, t_s);
    return false;
  }
  for (std::size_t i = 0; i < hand_.fingertips.size(); ++i)
    if (!ContactHealth(i)) return false;
  return true;
}

// Fingertip `tip`: pressed through the object, or out of contact too long, ends the run.
bool Episode::ContactHealth(std::size_t tip) {
  Loop& l = *loop_;
  EpisodeSummary& s = l.s;
  const sim::ContactState& c = sim_->contacts()[tip];
  s.min_dr_m = std::min(s.min_dr_m, c.dr);
  s.max_dr_m = std::max(s.max_dr_m, c.dr);
  if (c.dr >= hand_.fingertips[tip].radius) {
    s.status = RunStatus::kDiverged;
    s.status_detail =
        fmt::format("fingertip {} pressed through the object (dr = {:.4f} m >= r)", tip + 1, c.dr);
    return false;
  }
  if (c.in_contact) {
    l.lost_since[tip] = -1;
    if (c.normal_force > 0)
      s.max_tangential_over_normal =
          std::max(s.max_tangential_over_normal, c.tangential_force_W.norm() / c.normal_force);
    return true;
  }
  if (l.lost_since[tip] < 0) l.lost_since[tip] = sim_->time_us();
  if (sim_->time_us() - l.lost_since[tip] <=
      SecondsToUs(scenario_.termination.contact_loss_timeout_s))
    return true;
  s.status = RunStatus::kDropped;
  s.status_detail =
      fmt::format("fingertip {} out of contact for more than {} s (since t = {:.4f} s)", tip + 1,
                  scenario_.termination.contact_loss_timeout_s, UsToSeconds(l.lost_since[tip]));
  return false;
}

// Each estimating camera's own newest measurement and its share of the newest fused one (rigs
// of two or more estimating cameras; none otherwise). With a controller that reads the true
// pose and no frames asked for, the cameras do not run: their columns say "no measurement".
std::vector<CameraTraceSample> Episode::CameraSamples() const {
  const Loop& l = *loop_;
  std::vector<CameraTraceSample> out;
  const std::optional<CameraMeasurement>& fused = l.gate->latest();
  for (std::size_t k = 0; k < l.trace_cameras.size(); ++k) {
    CameraTraceSample c;
    c.name = l.trace_cameras[k];
    const bool runs = k < l.gate->cameras();
    c.latest = runs && l.gate->camera_latest(k) ? &*l.gate->camera_latest(k) : nullptr;
    if (fused && k < fused->contributions.size())
      c.tags_used = static_cast<int>(fused->contributions[k].tag_ids.size());
    out.push_back(c);
  }
  return out;
}

// A trace row at the current time.
void Episode::TraceStage() {
  Loop& l = *loop_;
  const control::ControlOutput& out = l.out;
  TraceSample r;
  r.t_us = sim_->time_us();
  r.X_WO = sim_->object().X_WO;
  r.x_d = scenario_.controller.x_d;
  r.R_d = scenario_.controller.R_d.rotation;
  r.contacts = sim_->contacts();
  r.torques = out.torques;
  r.energy =
      ComputeEnergy(hand_, object_, l.kin, *sim_, l.context.gains, out.target, out.torques.x_c);
  r.available = l.available;
  r.mode = out.mode;
  r.availability_code = l.gate->availability().TraceCode();
  r.latest = l.gate->latest() ? &*l.gate->latest() : nullptr;
  r.cameras = CameraSamples();
  r.R_vir = out.R_vir;
  r.latched = l.state.switches > 0 || out.mode == control::ControlMode::kVirtualFrame;
  r.x_d_vir = l.state.x_d_vir;
  r.R_d_vir = l.state.R_d_vir;
  r.target_position = out.target.position;
  if (l.outputs.trace) {
    std::vector<double> row;
    TraceRowSink sink{nullptr, &row};
    WriteTraceRow(r, &sink);
    l.outputs.trace->AddRow(row);
  }
  l.last_logged_us = sim_->time_us();
}

void Episode::ProgressStage() {
  Loop& l = *loop_;
  if (!l.outputs.progress || l.step % 2000 != 0) return;
  const auto now = Clock::now();
  if (now - l.last_progress > std::chrono::milliseconds(200)) {
    l.outputs.progress(UsToSeconds(sim_->time_us()));
    l.last_progress = now;
  }
}

// The run has ended: the final row and the summary's end-of-run figures.
bool Episode::End() {
  Loop& l = *loop_;
  l.done = true;
  if (l.last_logged_us != sim_->time_us()) {
    model::ComputeKinematics(hand_, sim_->q(), &l.kin);
    TraceStage();
  }
  EpisodeSummary& s = l.s;
  const Scenario& sc = scenario_;
  s.physics_steps = l.step;
  s.slip_steps = sim_->slip_steps();
  s.sim_time_s = UsToSeconds(sim_->time_us());
  s.wall_time_s = Since(l.wall_start);
  s.real_time_factor = s.wall_time_s > 0 ? s.sim_time_s / s.wall_time_s : 0.0;
  const sim::ObjectState& o = sim_->object();
  s.final_position_error_m = (o.X_WO.translation() - sc.controller.x_d).norm();
  s.final_attitude_error_deg =
      Degrees(RotationDistance(o.X_WO.linear(), sc.controller.R_d.rotation));
  const bool converged = s.status == RunStatus::kOk &&
                         s.final_position_error_m <= sc.termination.position_tolerance_m &&
                         s.final_attitude_error_deg <= sc.termination.attitude_tolerance_deg;
  s.time_to_converge_s = converged ? l.last_out_of_tolerance : kNaN;
  s.grasp_kept = s.status == RunStatus::kOk && s.min_dr_m > 0.0 && s.max_dr_m < kMaxAllowedDr;
  s.equilibrium = CheckEquilibrium(*sim_);
  s.outage = l.outages.Finish(s.sim_time_s);
  s.switch_count = l.state.switches;
  std::size_t estimating = 0;
  for (std::size_t i = 0; i < l.rigs.size(); ++i) {
    if (!l.rigs[i]) continue;
    if (l.rigs[i]->Drain()) CountFrame(i);  // a capture still developing on the second thread
    const CameraTimings& ct = l.rigs[i]->timings();
    s.stage_times.scene += ct.scene;
    s.stage_times.render += ct.render;
    s.stage_times.detect += ct.detect;
    s.stage_times.pose += ct.pose;
    s.stage_times.camera_wait += ct.wait;
    s.overlapped_frames += ct.overlapped_frames;
    if (l.rigs[i]->estimates())
      s.cameras[i].fused_contributions = l.gate->contributions(estimating++);
  }
  if (l.video) l.video->Flush();
  if (l.outputs.progress) l.outputs.progress(s.sim_time_s);
  return false;
}

bool Episode::done() const { return loop().done; }
TimeUs Episode::time_us() const { return sim_->time_us(); }
EpisodeSummary Episode::summary() const {
  EpisodeSummary s = loop().s;
  if (loop().done) return s;
  // Mid-run: the counters and times so far (the end-of-run figures come with End).
  s.physics_steps = loop().step;
  s.slip_steps = sim_->slip_steps();
  s.sim_time_s = time_s();
  s.wall_time_s = Since(loop().wall_start);
  s.real_time_factor = s.wall_time_s > 0 ? s.sim_time_s / s.wall_time_s : 0.0;
  s.switch_count = loop().state.switches;
  return s;
}
const Eigen::VectorXd& Episode::q() const { return sim_->q(); }
const Eigen::VectorXd& Episode::qd() const { return sim_->qd(); }
const sim::ObjectState& Episode::object_state() const { return sim_->object(); }
const std::vector<sim::ContactState>& Episode::contacts() const { return sim_->contacts(); }
const model::KinematicsData& Episode::kinematics() const { return loop().kin; }
const CapturedFrame* Episode::last_frame(int camera) const {
  const Loop& l = loop();
  if (camera < 0 || camera >= static_cast<int>(l.rigs.size())) return nullptr;
  const std::unique_ptr<CameraRig>& rig = l.rigs[static_cast<std::size_t>(camera)];
  return rig && l.s.cameras[static_cast<std::size_t>(camera)].frames > 0 ? &rig->last_frame()
                                                                         : nullptr;
}
const std::optional<CameraMeasurement>& Episode::last_measurement() const {
  return loop().gate->latest();
}
PoseAvailability Episode::availability() const { return loop().gate->availability(); }
const control::ControllerState& Episode::controller_state() const { return loop().state; }
const control::ControlOutput& Episode::control_output() const { return loop().out; }

}  // namespace vfg::cosim
