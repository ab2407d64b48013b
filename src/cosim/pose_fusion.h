#pragma once
// One object pose from the measurements several estimating cameras release at one control
// update: a joint fit over the tag corners each camera detected, with the cameras' known poses
// (camera/vision/multi_view_pose.h), gated as one camera's estimate is. The fused measurement
// carries each camera's share (its tags used, or why it gave none). Cameras need not be
// synchronised: the fit takes the views released at this update and is stamped with the newest
// capture time among them (captures released together differ by less than a frame period).
//
// Estimators that report no tag detections (the oracle, a plug-in returning poses only) cannot
// be fitted jointly: their measurements are then fused by taking the valid one with the most
// tags (the first camera's on a tie).

#include <optional>
#include <vector>

#include "camera/vision/pose_estimator.h"
#include "camera/vision/vision_pipeline.h"
#include "cosim/camera_rig.h"

namespace vfg::cosim {

class PoseFusion {
 public:
  /// `cameras`: the rig's estimating cameras, in the order measurements are given to Fuse.
  PoseFusion(const std::vector<const CameraSetup*>& cameras, const cam::VisionConfig& vision);

  /// One measurement from `released` (released[i]: camera i's measurement at this update, if
  /// any; at least one).
  CameraMeasurement Fuse(const std::vector<std::optional<CameraMeasurement>>& released);

 private:
  CameraMeasurement FuseCorners(const std::vector<std::optional<CameraMeasurement>>& released);
  CameraMeasurement FusePoses(const std::vector<std::optional<CameraMeasurement>>& released) const;

  std::vector<cam::PoseEstimator> gates_;  // one per camera: its intrinsics and image gates
  cam::PoseEstimatorConfig config_;
  cam::PoseEstimatorState state_;  // the fused pose's previous estimate (consistency)
};

}  // namespace vfg::cosim
