#pragma once
// One run of a scenario: Bullet physics, the camera (render -> AprilTag pose, with latency) and
// the paper's controller in a multi-rate loop (physics every dt, camera at its frame times,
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

#include "cosim/camera_rig.h"
#include "cosim/outage_tracker.h"
#include "cosim/scenario.h"
#include "cosim/trace.h"
#include "model/hand_arm_model.h"
#include "model/object_model.h"

namespace vfg::sim {
class Simulation;
}

namespace vfg::cosim {

/// How a run ended.
enum class RunStatus { kOk, kDiverged, kDropped, kError };
const char* ToString(RunStatus s);

/// Forces at the end of a run, compared with the soft-tip law and the pure-normal balance.
struct EquilibriumCheck {
  std::vector<double> normal_force_N;          ///< f_i
  std::vector<double> k_dr2_N;                 ///< k dr_i^2
  std::vector<double> balance_force_N;         ///< forces with sum f_i n_i = 0 and the same total
  std::vector<double> tangential_over_normal;  ///< |f_t,i| / f_i
  double max_law_error = 0.0;                  ///< max_i |f_i - k dr_i^2| / f_i
  double max_balance_error = 0.0;              ///< max_i |f_i - balance_i| / balance_i
};

/// Wall-clock time per stage of the loop [s].
struct StageTimes {
  double physics = 0, control = 0, scene = 0, render = 0, detect = 0, pose = 0, video = 0;
};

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
  std::string controller;  ///< variant
  OutageStats outage;
  int switch_count = 0;  ///< object <-> virtual-frame switches
  std::int64_t camera_frames = 0, valid_frames = 0;
  std::map<std::string, int> unavailable_reasons;  ///< vision's reasons, per frame
  StageTimes stage_times;
};

/// What a run writes besides its summary (all optional).
struct EpisodeOutputs {
  Trace* trace = nullptr;
  std::filesystem::path video_file;  ///< camera.mp4 (empty: none)
  /// Called with each completed camera frame and the controller's mode name.
  std::function<void(const CapturedFrame&, const std::string& mode)> on_frame;
  /// Called now and then with the simulated time reached.
  std::function<void(double)> progress;
  /// Render depth and instance masks for each frame (datasets).
  bool depth_and_mask = false;
};

/// Codes of the trace's `unavailable_reason` column.
namespace reason_code {
inline constexpr int kAvailable = 0;
inline constexpr int kNoMeasurementYet = 1;
inline constexpr int kStale = 2;
inline constexpr int kRecovering = 3;
inline constexpr int kVisionBase = 10;  ///< 10 + cam::UnavailableReason
}  // namespace reason_code
/// Legend of the reason codes (for summary.json).
std::map<int, std::string> ReasonCodeLegend();

class Episode {
 public:
  /// Loads the models the scenario names (throws vfg::Error for missing or invalid assets).
  explicit Episode(const Scenario& scenario);
  ~Episode();

  /// Runs to the scenario's duration or to the first failure. With the oracle controller the
  /// camera runs only when `outputs` asks for a video or frames.
  EpisodeSummary Run(const EpisodeOutputs& outputs = {});

  const Scenario& scenario() const { return scenario_; }
  const model::HandArmModel& hand() const { return hand_; }
  const model::RigidObjectModel& object() const { return object_; }
  /// The simulation (its state is the end of the last Run).
  const sim::Simulation& simulation() const { return *sim_; }
  /// Body the camera rides on, or -1 for a camera fixed in the world (or no camera).
  int camera_mount_body() const { return camera_mount_body_; }

  /// The trace's column names (fixed).
  static std::vector<std::string> TraceColumns();

 private:
  Scenario scenario_;
  model::HandArmModel hand_;
  model::RigidObjectModel object_;
  std::unique_ptr<sim::Simulation> sim_;
  int camera_mount_body_ = -1;
};

}  // namespace vfg::cosim
