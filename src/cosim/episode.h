#pragma once
// One run of a scenario: Bullet physics, the camera (render -> estimated pose, with latency) and
// the scenario's controller in a multi-rate loop (physics every dt, camera at its frame times,
// control at rate_hz with torques held in between), with ground truth, divergence/drop
// detection, the availability bookkeeping, a trace and a summary.

#include <Eigen/Core>
#include <array>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "control/controller.h"
#include "control/controller_registry.h"
#include "core/enum_names.h"
#include "core/record_fields.h"
#include "cosim/camera_rig.h"
#include "cosim/camera_video.h"
#include "cosim/grasp_checks.h"
#include "cosim/measurement_gate.h"
#include "cosim/outage_tracker.h"
#include "cosim/scenario.h"
#include "cosim/trace.h"
#include "cosim/trace_row.h"
#include "model/hand_arm_model.h"
#include "model/object_model.h"

namespace vfg::cosim {

/// How a run ended.
enum class RunStatus { kOk, kDiverged, kDropped, kError };
inline constexpr EnumTable<RunStatus, 4> kRunStatusNames = {{{RunStatus::kOk, "ok"},
                                                             {RunStatus::kDiverged, "diverged"},
                                                             {RunStatus::kDropped, "dropped"},
                                                             {RunStatus::kError, "error"}}};
constexpr const auto& NamesOf(RunStatus) { return kRunStatusNames; }

/// Wall-clock time per stage of the loop [s].
struct StageTimes {
  double physics = 0, control = 0, scene = 0, render = 0, detect = 0, pose = 0, video = 0;
  /// Waiting for captures developed on the second thread (render, detect and pose then ran
  /// there, alongside physics and control).
  double camera_wait = 0;

  // summary.json's stage_wall_time_s, one line each (core/record_fields.h).
  template <class Self, class V>
  static void Fields(Self& s, V& v) {
    v("physics", s.physics);
    v("control", s.control);
    v("scene", s.scene);
    v("render", s.render);
    v("detect", s.detect);
    v("pose", s.pose);
    v("video", s.video);
    v("camera_wait", s.camera_wait);
  }
};

/// One camera of the rig over a run.
struct CameraStats {
  std::string name;
  CameraRole role = CameraRole::kEstimate;
  std::int64_t frames = 0, valid_frames = 0;  ///< valid: its own estimate (estimating cameras)
  std::map<cam::UnavailableReason, int> unavailable_reasons;  ///< its own, per frame
  /// Fused measurements that used its tags (rigs of two or more estimating cameras).
  std::int64_t fused_contributions = 0;

  // An entry of summary.json's cameras, one line each (core/record_fields.h).
  template <class Self, class V>
  static void Fields(Self& s, V& v) {
    v("name", s.name);
    v("role", s.role);
    v("frames", s.frames);
    v("valid_frames", s.valid_frames);
    v("unavailable_reasons", s.unavailable_reasons);
    v("fused_contributions", s.fused_contributions);
  }
};

/// Version of summary.json's layout (its `schema_version`); raised when a key changes meaning
/// or goes away.
inline constexpr int kSummarySchemaVersion = 1;

struct EpisodeSummary {
  RunStatus status = RunStatus::kOk;
  std::string status_detail;
  bool grasp_kept = true;  ///< all contacts kept the whole run with 0 < dr < 0.03 m
  double final_position_error_m = 0.0;
  double final_attitude_error_deg = 0.0;
  /// First time after which both errors stayed within tolerance to the end (NaN: never).
  double time_to_converge_s = 0.0;
  double min_dr_m = 0.0, max_dr_m = 0.0;
  double sim_time_s = 0.0, wall_time_s = 0.0, real_time_factor = 0.0;
  long long physics_steps = 0, control_steps = 0, slip_steps = 0;
  double max_tangential_over_normal = 0.0;
  EquilibriumCheck equilibrium;
  // The pose-availability side (camera runs; the oracle is always available).
  std::string controller;  ///< the registered controller that ran
  OutageStats outage;
  int switch_count = 0;  ///< object <-> virtual-frame switches
  std::int64_t camera_frames = 0, valid_frames = 0;
  /// Frames captured as regions of interest and as whole images by reason (estimation.roi), and
  /// the regions' pixels all together.
  std::map<CaptureExtent, std::int64_t> capture_extents;
  std::int64_t region_pixels = 0;
  std::int64_t overlapped_frames = 0;                         ///< developed on the second thread
  std::map<cam::UnavailableReason, int> unavailable_reasons;  ///< vision's reasons, per frame
  /// Per camera of the rig, in rig order (the counters above add up its estimating cameras).
  std::vector<CameraStats> cameras;
  StageTimes stage_times;

  // summary.json's fields, one line each: key, member, how it is written (core/record_fields.h);
  // the Python module's summary dict and ReadSummary (sweeps, merges) walk the same list. An
  // error summary (RecordPart::kEssential) has the Essential() ones.
  template <class Self, class V>
  static void Fields(Self& s, V& v) {
    v.Version("schema_version", kSummarySchemaVersion, Essential());
    v("status", s.status, Essential());
    v("status_detail", s.status_detail, Essential());
    v("grasp_kept", s.grasp_kept, Essential());
    v("final_position_error_m", s.final_position_error_m);
    v("final_attitude_error_deg", s.final_attitude_error_deg);
    v("time_to_converge_s", s.time_to_converge_s);
    v("min_dr_m", s.min_dr_m);
    v("max_dr_m", s.max_dr_m);
    v("sim_time_s", s.sim_time_s);
    v("wall_time_s", s.wall_time_s);
    v("real_time_factor", s.real_time_factor);
    v("physics_steps", s.physics_steps);
    v("control_steps", s.control_steps);
    v("slip_steps", s.slip_steps);
    v("max_tangential_over_normal", s.max_tangential_over_normal);
    v("controller", s.controller);
    v("unavailable_intervals", s.outage.unavailable_intervals);
    v("longest_outage_s", s.outage.longest_outage_s);
    v("switch_count", s.switch_count);
    v("max_switch_torque_jump_ratio", s.outage.max_loss_torque_jump_ratio);
    v("max_recovery_torque_jump_ratio", s.outage.max_recovery_torque_jump_ratio);
    v("position_error_at_loss_m", s.outage.position_error_at_loss_m);
    v("position_error_at_recovery_m", s.outage.position_error_at_recovery_m);
    v("max_position_error_during_outage_m", s.outage.max_position_error_during_outage_m);
    v("camera_frames", s.camera_frames);
    v("valid_frames", s.valid_frames);
    v("unavailable_reasons", s.unavailable_reasons);
    v("capture_extents", s.capture_extents);
    v("region_pixels", s.region_pixels);
    v.List("cameras", s.cameras, WrittenFrom(2));
    v.Derived("trace_unavailable_reason_codes", LegendJson(AvailabilityCodeLegend()));
    v.Derived("trace_mode_codes", LegendJson(EnumCodeLegend<control::ControlMode>()));
    v.Section("stage_wall_time_s", s.stage_times);
    v("overlapped_frames", s.overlapped_frames);
    v.Section("equilibrium", s.equilibrium);
  }
};

/// What a run writes besides its summary (all optional).
struct EpisodeOutputs {
  Trace* trace = nullptr;
  std::filesystem::path video_file;  ///< camera.mp4 (empty: none)
  /// Called with each completed camera frame and the controller's mode.
  std::function<void(const CapturedFrame&, control::ControlMode mode)> on_frame;
  /// Called now and then with the simulated time reached.
  std::function<void(double)> progress;
  /// Render depth and instance masks for each frame (datasets).
  bool depth_and_mask = false;
  /// Render the record-only cameras too (they run anyway for a video or frame callbacks).
  bool record_cameras = false;
  /// Capture whole images where regions of interest (estimation.roi) would do: for a reader of
  /// the frames between steps (the Python module's Episode.frame). The trace is the same.
  bool whole_images = false;
};

/// A controller and an estimator given in code instead of the ones the scenario names (e.g. the
/// Python module's callbacks). Either may be left out.
struct EpisodePlugins {
  std::optional<control::ControllerEntry> controller;  ///< instead of `controller.variant`
  std::optional<EstimatorEntry> estimator;             ///< instead of `estimation.estimator`
};

/// One run of a scenario that can be stepped. Run() is Reset() and Step() until done(), with
/// the outputs; between steps everything a user would want to look at can be read.
///
/// One Step() is the stages that fall due at the current time t, in this order:
///   1 Capture    the camera takes its sub-frame at t; a completed exposure is rendered and
///                estimated (CameraRig, the scenario's estimator)
///   2 Estimate   at a control update: the measurement released by t, and whether it counts
///                as available (MeasurementGate)
///   3 Control    the controller's torques; at an object <-> virtual-frame switch the other
///                mode's torque too (the torque jump), outage bookkeeping and the trace row
///   4 Physics    one Bullet step of physics.dt_s (not after the last control update)
///   5 Health     non-finite or blown-up state, pressed-through or lost contacts: the end
class Episode {
 public:
  /// Loads the models the scenario names (throws vfg::Error for missing or invalid assets) and
  /// validates the scenario (so that one built in code is checked too).
  explicit Episode(const Scenario& scenario, EpisodePlugins plugins = {});
  ~Episode();

  /// Puts the world in the initial state and starts a run writing `outputs`. With a controller
  /// that reads the true pose, the camera runs only when `outputs` asks for a video or frames.
  void Reset(const EpisodeOutputs& outputs = {});
  /// One physics step with the stages that fall due (see above). Returns false once the run has
  /// ended (duration reached, diverged or dropped); stepping an ended run does nothing.
  bool Step();
  /// Steps until the simulated time reaches t_s or the run ends; returns Step()'s verdict.
  bool StepUntil(double t_s);
  /// Reset(outputs), Step() to the end, and the summary.
  EpisodeSummary Run(const EpisodeOutputs& outputs = {});
  /// Ends a running episode with status `error` and `detail` (e.g. a plug-in that failed
  /// mid-step); the summary is completed as at any other end. Does nothing once done().
  void Abort(const std::string& detail);

  // ---- Between steps (after Reset) ----
  bool done() const;
  TimeUs time_us() const;
  double time_s() const { return UsToSeconds(time_us()); }
  /// The summary: mid-run the counters, times and switches so far (errors, equilibrium and
  /// outage figures are computed when the run ends); final once done().
  EpisodeSummary summary() const;
  /// Joint state, the true object state and the fingertip contacts (dr, forces) now.
  const Eigen::VectorXd& q() const;
  const Eigen::VectorXd& qd() const;
  const sim::ObjectState& object_state() const;
  const std::vector<sim::ContactState>& contacts() const;
  /// The hand's kinematics at the last control update.
  const model::KinematicsData& kinematics() const;
  /// The last completed frame of camera `camera` of the rig (colour; depth and mask when asked
  /// for), or nullptr.
  const CapturedFrame* last_frame(int camera = 0) const;
  /// The newest released measurement (valid or not), if any.
  const std::optional<CameraMeasurement>& last_measurement() const;
  /// Whether the pose was available at the last control update, and why not.
  PoseAvailability availability() const;
  /// The controller's state (mode, latched virtual targets) and its last output (torques,
  /// target, R_vir).
  const control::ControllerState& controller_state() const;
  const control::ControlOutput& control_output() const;

  const Scenario& scenario() const { return scenario_; }
  const model::HandArmModel& hand() const { return hand_; }
  const model::RigidObjectModel& object() const { return object_; }
  /// The simulation (its state is the end of the last step).
  const sim::Simulation& simulation() const { return *sim_; }
  /// Body camera `camera` of the rig rides on, or -1 for a camera fixed in the world (or none).
  int camera_mount_body(int camera = 0) const;

  /// The trace's column names for `scenario` (a rig of several cameras adds per-camera columns).
  static std::vector<std::string> TraceColumns(const Scenario& scenario);

 private:
  struct Loop;
  const Loop& loop() const;
  void MakeCameras(const EpisodeOutputs& outputs, bool reads_truth);
  void CaptureStage(TimeUs t);
  // Counts camera i's last completed frame and hands it to the video and the frame callback.
  void CountFrame(std::size_t i);
  std::vector<CameraFrustum> Frusta(std::size_t i) const;
  std::vector<CameraTraceSample> CameraSamples() const;
  std::optional<control::PoseMeasurement> EstimateStage(TimeUs t);
  bool ControlStage(TimeUs t);
  void ProbeSwitch(const control::ControllerState& before, const control::ControlOutput& out);
  void PhysicsStage();
  bool HealthStage();
  bool ContactHealth(std::size_t tip);
  void TraceStage();
  void ProgressStage();
  bool End();

  Scenario scenario_;
  EpisodePlugins plugins_;
  model::HandArmModel hand_;
  model::RigidObjectModel object_;
  std::unique_ptr<sim::Simulation> sim_;
  std::vector<int> camera_mount_bodies_;  // per camera of the rig
  std::unique_ptr<Loop> loop_;
};

}  // namespace vfg::cosim
