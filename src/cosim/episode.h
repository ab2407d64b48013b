#pragma once
// One run of a scenario: Bullet physics and the paper's controller in a multi-rate loop
// (physics every dt, control at rate_hz with torques held in between), with ground truth,
// divergence/drop detection, a trace and a summary.

#include <Eigen/Core>
#include <array>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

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
  std::vector<double> normal_force_N;  ///< f_i
  std::vector<double> k_dr2_N;  ///< k dr_i^2
  std::vector<double> balance_force_N;  ///< forces with sum f_i n_i = 0 and the same total
  std::vector<double> tangential_over_normal;  ///< |f_t,i| / f_i
  double max_law_error = 0.0;  ///< max_i |f_i - k dr_i^2| / f_i
  double max_balance_error = 0.0;  ///< max_i |f_i - balance_i| / balance_i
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
};

/// Called now and then with the simulated time reached.
using ProgressCallback = std::function<void(double sim_time_s)>;

class Episode {
 public:
  /// Loads the models the scenario names (throws vfg::Error for missing or invalid assets).
  explicit Episode(const Scenario& scenario);
  ~Episode();

  /// Runs to the scenario's duration or to the first failure, appending rows to `trace`.
  EpisodeSummary Run(Trace* trace, const ProgressCallback& progress = {});

  const Scenario& scenario() const { return scenario_; }
  const model::HandArmModel& hand() const { return hand_; }
  const model::RigidObjectModel& object() const { return object_; }
  /// The simulation (its state is the end of the last Run).
  const sim::Simulation& simulation() const { return *sim_; }
  /// Body the camera rides on, or -1 for a camera fixed in the world (or no camera).
  int camera_mount_body() const { return camera_mount_body_; }

  /// The trace's column names (fixed for a scenario).
  static std::vector<std::string> TraceColumns();

 private:
  Scenario scenario_;
  model::HandArmModel hand_;
  model::RigidObjectModel object_;
  std::unique_ptr<sim::Simulation> sim_;
  int camera_mount_body_ = -1;
};

}  // namespace vfg::cosim
