#pragma once
// Whether the object's pose counts as available to the controller at a control update, and the
// pose it gets: the newest released camera measurement, unless it is invalid, too old, or the
// estimate is still recovering from a loss; optionally carried from its capture time to now
// along the fingertips. A controller that reads the true pose (the oracle) always gets it.
// With several estimating cameras, the measurements released at an update are fused into one
// (cosim/pose_fusion.h) and the rules act on the fused measurement.

#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>

#include "control/controller.h"
#include "core/enum_names.h"
#include "cosim/camera_rig.h"
#include "cosim/pose_fusion.h"
#include "cosim/scenario.h"
#include "model/kinematics.h"
#include "sim/simulation.h"

namespace vfg::cosim {

/// The state of the pose at a control update.
enum class Availability {
  kAvailable,         ///< the controller gets a pose
  kNoMeasurementYet,  ///< no measurement released yet
  kStale,             ///< the newest valid measurement is older than max_measurement_age_s
  kRecovering,        ///< valid again, but not yet for recovery_frames frames in a row
  kVisionUnavailable  ///< the newest measurement is invalid (see the vision reason)
};
inline constexpr EnumTable<Availability, 5> kAvailabilityNames = {
    {{Availability::kAvailable, "available"},
     {Availability::kNoMeasurementYet, "no_measurement_yet"},
     {Availability::kStale, "stale"},
     {Availability::kRecovering, "recovering"},
     {Availability::kVisionUnavailable, "invalid_measurement"}}};
constexpr const auto& NamesOf(Availability) { return kAvailabilityNames; }

/// Why the pose is (un)available, as the trace's `unavailable_reason` column codes it.
struct PoseAvailability {
  Availability state = Availability::kNoMeasurementYet;
  cam::UnavailableReason vision_reason = cam::UnavailableReason::kNoTag;  ///< kVisionUnavailable
  /// 0-3: the state's code; 10 + the vision reason's code for kVisionUnavailable.
  int TraceCode() const;
};

/// Legend of the trace codes (for summary.json).
std::map<int, std::string> AvailabilityCodeLegend();

class MeasurementGate {
 public:
  /// `rigs`: the estimating cameras (none when the controller reads the true pose).
  MeasurementGate(const Scenario& scenario, std::vector<CameraRig*> rigs, bool reads_truth);
  ~MeasurementGate();

  /// Pose for the control update at t, or nullopt when unavailable (availability() says why).
  /// `kin` holds the hand's kinematics at t (for carrying a measurement along the fingertips).
  std::optional<control::PoseMeasurement> At(TimeUs t, const sim::ObjectState& truth,
                                             const model::KinematicsData& kin);

  const PoseAvailability& availability() const { return availability_; }
  /// The newest released measurement (valid or not; fused with several cameras).
  const std::optional<CameraMeasurement>& latest() const { return latest_; }
  /// The estimating cameras it reads (none when the controller reads the true pose).
  std::size_t cameras() const { return rigs_.size(); }
  /// The newest measurement released by estimating camera i itself (its own estimate).
  const std::optional<CameraMeasurement>& camera_latest(std::size_t i) const {
    return camera_latest_[i];
  }
  /// Fused measurements so far that used tags of estimating camera i.
  std::int64_t contributions(std::size_t i) const { return contributions_[i]; }

 private:
  std::optional<CameraMeasurement> Released(TimeUs t);
  void Classify(TimeUs t);
  void Remember(TimeUs t, const model::KinematicsData& kin);
  void Propagate(TimeUs t_capture, const model::KinematicsData& kin,
                 control::PoseMeasurement* m) const;

  const Scenario& sc_;
  std::vector<CameraRig*> rigs_;
  bool reads_truth_;
  std::unique_ptr<PoseFusion> fusion_;  // with two or more estimating cameras
  std::vector<std::optional<CameraMeasurement>> camera_latest_;
  std::vector<std::int64_t> contributions_;
  PoseAvailability availability_;
  std::optional<CameraMeasurement> latest_;
  std::deque<std::pair<TimeUs, control::FingertipSnapshot>> history_;
  int consecutive_valid_ = 0;
  bool available_ = false;
};

}  // namespace vfg::cosim
