#pragma once
// Bookkeeping of the object pose's availability over a run: the unavailable intervals, the
// errors at loss and recovery, the worst error while lost, and the torque jumps at switches.

#include <Eigen/Core>
#include <limits>
#include <utility>
#include <vector>

namespace vfg::cosim {

struct OutageStats {
  std::vector<std::pair<double, double>> unavailable_intervals;  ///< [t0, t1] [s]; t1 = end if open
  double position_error_at_loss_m = std::numeric_limits<double>::quiet_NaN();  ///< first loss
  double position_error_at_recovery_m =
      std::numeric_limits<double>::quiet_NaN();  ///< first recovery
  double max_position_error_during_outage_m = std::numeric_limits<double>::quiet_NaN();
  double max_loss_torque_jump_ratio = std::numeric_limits<double>::quiet_NaN();
  double max_recovery_torque_jump_ratio = std::numeric_limits<double>::quiet_NaN();
  double longest_outage_s = 0.0;
};

class OutageTracker {
 public:
  /// One control update: whether the pose is available now and the true position error.
  void Update(double t_s, bool available, double position_error_m);
  /// A switch happened now; `jump_ratio` = |u_new - u_old| / |u_old| at the same state.
  void RecordSwitch(bool loss, double jump_ratio);
  /// Closes an open outage at the end of the run.
  OutageStats Finish(double t_end_s);

 private:
  static void Max(double* acc, double v);
  OutageStats stats_;
  bool started_ = false;
  bool available_ = false;
  bool ever_available_ = false;
  double lost_since_ = 0.0;
};

}  // namespace vfg::cosim
