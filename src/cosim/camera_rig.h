#pragma once
// The camera in the loop: captures scheduled from the frame index (capture offset + i / fps,
// integer microseconds), sub-frames over the exposure for motion blur, rendering, image noise,
// pose estimation (the scenario's estimator), and release of each measurement after the exposure
// plus the camera's latency. Latency is modelled, not incurred: a measurement waits in a queue.
//
// Timeline of capture i: exposure [t_i, t_i + exposure]; sub-frame k renders the physics state at
// the first physics time >= t_i + (k + 1/2) exposure / n; the measurement is stamped t_i and
// released at t_i + exposure + latency.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "camera/render/renderer.h"
#include "cosim/camera_setup.h"
#include "cosim/estimator.h"
#include "cosim/scene_builder.h"
#include "model/hand_arm_model.h"
#include "model/kinematics.h"

namespace vfg::cosim {

/// A measurement as the controller receives it.
struct CameraMeasurement {
  std::int64_t frame = 0;
  TimeUs t_capture_us = 0;
  TimeUs t_release_us = 0;
  bool valid = false;
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();  ///< when valid
  /// Why not valid, and details (when not valid).
  cam::UnavailableReason reason = cam::UnavailableReason::kNoTag;
  std::string detail;
  std::vector<int> tag_ids;
  double reprojection_rms_px = 0.0;
};

/// Wall-clock time spent per stage [s].
struct CameraTimings {
  double scene = 0.0, render = 0.0, detect = 0.0, pose = 0.0;
  std::int64_t frames = 0;
};

class CameraRig {
 public:
  /// `keep_depth_mask`: render depth and instance mask too (videos need only colour); they are
  /// then whole images. `estimator` turns each frame into a measurement. `roi`: the region of
  /// interest (roi_planner.h), used when the estimator accepts regions and `whole_images` is
  /// false (videos, datasets and frame callbacks need whole images).
  CameraRig(const CameraSetup& setup, std::unique_ptr<Estimator> estimator,
            const SceneBuilder& scenes, const model::HandArmModel& hand, int mount_body,
            bool keep_depth_mask, const RoiOptions& roi, bool whole_images);
  ~CameraRig();

  /// Offers the physics state at time t (q: joint angles, X_WO: true object pose; the occluders
  /// are placed along their paths only when a sub-frame is taken). Renders and estimates when
  /// the exposure of the current capture is complete; returns true then (last_frame() holds it).
  bool Observe(TimeUs t_us, const Eigen::VectorXd& q, const Eigen::Isometry3d& X_WO,
               const std::vector<OccluderSpec>& occluders);

  /// The newest measurement released at or before t, if a new one was released since the last
  /// call (older released ones are dropped).
  std::optional<CameraMeasurement> TakeReleased(TimeUs t_us);

  const CapturedFrame& last_frame() const { return frame_; }
  const CameraTimings& timings() const { return timings_; }
  const cam::CameraConfig& camera() const { return setup_.camera; }

 private:
  void StartCapture();
  void Finish();

  const CameraSetup& setup_;
  const SceneBuilder& scenes_;
  int mount_body_;
  bool keep_depth_mask_;
  cam::Renderer renderer_;
  std::unique_ptr<Estimator> estimator_;
  model::KinematicsData kin_;
  RoiPlanner roi_;

  std::int64_t capture_index_ = 0;
  TimeUs t_capture_us_ = 0;
  std::vector<TimeUs> subframe_times_;
  std::vector<cam::Scene> subframe_scenes_;
  std::vector<Eigen::Isometry3d> subframe_X_WC_;
  std::vector<Eigen::Isometry3d> subframe_X_WO_;
  std::vector<std::vector<Eigen::Isometry3d>> subframe_X_WT_;  ///< fingertip frames
  std::size_t collected_ = 0;

  std::deque<CameraMeasurement> queue_;
  CapturedFrame frame_;
  CameraTimings timings_;
};

}  // namespace vfg::cosim
