#pragma once
// Whether the object's pose counts as available to the controller at a control update, and the
// pose it gets: the newest released camera measurement, unless it is invalid, too old, or the
// estimate is still recovering from a loss; optionally carried from its capture time to now
// along the fingertips. A controller that reads the true pose (the oracle) always gets it.

#include <deque>
#include <map>
#include <optional>
#include <string>
#include <utility>

#include "control/controller.h"
#include "core/enum_names.h"
#include "cosim/camera_rig.h"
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
     {Availability::kVisionUnavailable, "vision"}}};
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
  /// `rig` may be null when the controller reads the true pose.
  MeasurementGate(const Scenario& scenario, CameraRig* rig, bool reads_truth);

  /// Pose for the control update at t, or nullopt when unavailable (availability() says why).
  /// `kin` holds the hand's kinematics at t (for carrying a measurement along the fingertips).
  std::optional<control::PoseMeasurement> At(TimeUs t, const sim::ObjectState& truth,
                                             const model::KinematicsData& kin);

  const PoseAvailability& availability() const { return availability_; }
  /// The newest released measurement (valid or not).
  const std::optional<CameraMeasurement>& latest() const { return latest_; }

 private:
  void Classify(TimeUs t);
  void Remember(TimeUs t, const model::KinematicsData& kin);
  void Propagate(TimeUs t_capture, const model::KinematicsData& kin,
                 control::PoseMeasurement* m) const;

  const Scenario& sc_;
  CameraRig* rig_;
  bool reads_truth_;
  PoseAvailability availability_;
  std::optional<CameraMeasurement> latest_;
  std::deque<std::pair<TimeUs, control::FingertipSnapshot>> history_;
  int consecutive_valid_ = 0;
  bool available_ = false;
};

}  // namespace vfg::cosim
