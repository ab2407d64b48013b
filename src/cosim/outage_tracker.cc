#include "cosim/outage_tracker.h"

#include <cmath>

namespace vfg::cosim {

void OutageTracker::Max(double* acc, double v) {
  if (std::isnan(*acc) || v > *acc) *acc = v;
}

void OutageTracker::Update(double t_s, bool available, double position_error_m) {
  if (!started_) {
    // An outage at the very start (before the first measurement) counts from t = 0.
    started_ = true;
    available_ = available;
    if (!available) lost_since_ = t_s;
  } else if (available != available_) {
    if (!available) {
      lost_since_ = t_s;
      if (ever_available_ && std::isnan(stats_.position_error_at_loss_m))
        stats_.position_error_at_loss_m = position_error_m;
    } else {
      stats_.unavailable_intervals.emplace_back(lost_since_, t_s);
      stats_.longest_outage_s = std::max(stats_.longest_outage_s, t_s - lost_since_);
      if (ever_available_ && std::isnan(stats_.position_error_at_recovery_m))
        stats_.position_error_at_recovery_m = position_error_m;
    }
    available_ = available;
  }
  if (available) ever_available_ = true;
  if (!available && ever_available_)
    Max(&stats_.max_position_error_during_outage_m, position_error_m);
}

void OutageTracker::RecordSwitch(bool loss, double jump_ratio) {
  Max(loss ? &stats_.max_loss_torque_jump_ratio : &stats_.max_recovery_torque_jump_ratio,
      jump_ratio);
}

OutageStats OutageTracker::Finish(double t_end_s) {
  if (started_ && !available_) {
    stats_.unavailable_intervals.emplace_back(lost_since_, t_end_s);
    stats_.longest_outage_s = std::max(stats_.longest_outage_s, t_end_s - lost_since_);
  }
  return stats_;
}

}  // namespace vfg::cosim
