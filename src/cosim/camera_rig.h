#pragma once
// The camera in the loop: captures scheduled from the frame index (capture offset + i / fps,
// integer microseconds), sub-frames over the exposure for motion blur, rendering, image noise,
// pose estimation (the scenario's estimator), and release of each measurement after the exposure
// plus the camera's latency. Latency is modelled, not incurred: a measurement waits in a queue.
//
// Timeline of capture i: exposure [t_i, t_i + exposure]; sub-frame k renders the physics state at
// the first physics time >= t_i + (k + 1/2) exposure / n; the measurement is stamped t_i and
// released at t_i + exposure + latency.
//
// Overlap (estimation.overlap_camera): when the camera has latency, a completed capture is
// rendered and estimated ("developed") on a second thread while the physics goes on, and
// collected when its measurement is released or when the next capture begins (its region of
// interest is planned from this one's result), whichever comes first. The same computations run
// on the same inputs in the same order, so results are identical with and without overlap; with
// zero latency the measurement is needed at once and captures are developed in the calling
// thread as without it. last_frame() is then the last frame collected.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <deque>
#include <future>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "camera/render/renderer.h"
#include "cosim/camera_scene.h"
#include "cosim/camera_setup.h"
#include "cosim/estimator.h"
#include "cosim/scene_builder.h"
#include "model/hand_arm_model.h"
#include "model/kinematics.h"

namespace vfg::cosim {

/// What one estimating camera of a rig gave to a fused measurement (cosim/pose_fusion.h).
struct CameraContribution {
  bool released = false;     ///< it released a measurement at this control update
  std::vector<int> tag_ids;  ///< its tags used in the fused pose (empty: none)
  /// Why it gave nothing (released, tag_ids empty): its own gates' reason, or
  /// reprojection_error when the joint fit dropped its tags.
  cam::UnavailableReason reason = cam::UnavailableReason::kNoTag;
};

/// A measurement as the controller receives it.
struct CameraMeasurement {
  int camera = 0;  ///< the camera's index in the rig (of the newest view, when fused)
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
  /// The camera's pose at mid-exposure and the tags it detected (for a joint fit of several
  /// cameras; the detections of an estimator that reports none stay empty).
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  std::vector<cam::TagDetection> detections;
  /// Fused measurements: each estimating camera's share, in rig order (empty otherwise).
  std::vector<CameraContribution> contributions;
};

/// Wall-clock time spent per stage [s].
struct CameraTimings {
  double scene = 0.0, render = 0.0, detect = 0.0, pose = 0.0;
  /// Time the calling thread waited for captures developed on the second thread (overlap).
  double wait = 0.0;
  std::int64_t frames = 0;
  std::int64_t overlapped_frames = 0;  ///< developed on the second thread
};

/// How a camera of the rig runs.
struct CameraRigOptions {
  /// The camera's index in the rig (frames and measurements carry it).
  int camera = 0;
  /// Render depth and instance mask too (videos need only colour); they are then whole images.
  bool keep_depth_mask = false;
  /// The region of interest (roi_planner.h), used when the estimator accepts regions and
  /// `whole_images` is false (videos, datasets and frame callbacks need whole images).
  RoiOptions roi;
  bool whole_images = false;
  /// Develop captures on a second thread when the camera has latency (see above; the caller
  /// guarantees that the estimator may run on another thread).
  bool overlap = false;
};

class CameraRig {
 public:
  /// The camera at `viewpoint` (its scene builder's hand is the one observed). `estimator` turns
  /// each frame into a measurement; null for a record-only camera (it renders whole images and
  /// never releases a measurement).
  CameraRig(const CameraViewpoint& viewpoint, std::unique_ptr<Estimator> estimator,
            const CameraRigOptions& options);
  ~CameraRig();

  /// Offers the physics state at time t (q: joint angles, X_WO: true object pose; the occluders
  /// are placed along their paths only when a sub-frame is taken). Renders and estimates when
  /// the exposure of the current capture is complete (or collects a capture developed on the
  /// second thread); returns true when a frame was completed (last_frame() holds it).
  bool Observe(TimeUs t_us, const Eigen::VectorXd& q, const Eigen::Isometry3d& X_WO,
               const std::vector<OccluderSpec>& occluders);
  /// Collects a capture still developing on the second thread (at the end of a run); true if
  /// there was one (last_frame() holds it).
  bool Drain();

  /// The newest measurement released at or before t, if a new one was released since the last
  /// call (older released ones are dropped).
  std::optional<CameraMeasurement> TakeReleased(TimeUs t_us);

  const CapturedFrame& last_frame() const { return frame_; }
  const CameraTimings& timings() const { return timings_; }
  const cam::CameraConfig& camera() const { return setup().camera; }
  const CameraSetup& setup() const { return viewpoint_.setup; }
  /// False for a record-only camera.
  bool estimates() const { return estimator_ != nullptr; }
  /// True if captures are developed on the second thread.
  bool overlaps() const { return overlap_; }

 private:
  // One capture's inputs: its sub-frames' scenes and poses and its plan.
  struct Capture {
    std::int64_t index = 0;
    TimeUs t_capture_us = 0;
    std::vector<TimeUs> times;
    std::vector<cam::Scene> scenes;
    std::vector<Eigen::Isometry3d> X_WC, X_WO;
    std::vector<std::vector<Eigen::Isometry3d>> X_WT;  ///< fingertip frames
    std::size_t taken = 0;                             ///< sub-frames taken so far
    CapturePlan plan;
    double gain = 1.0;  ///< auto-exposure: set from the capture before
  };
  // What developing a capture gives.
  struct Developed {
    CameraMeasurement measurement;
    double render_s = 0.0, detect_s = 0.0, pose_s = 0.0;
    std::optional<double> metered_grey;  ///< auto-exposure: the tags used, if any
  };

  void StartCapture();
  void TakeSubframe(TimeUs t_us, const Eigen::VectorXd& q, const Eigen::Isometry3d& X_WO,
                    const std::vector<OccluderSpec>& occluders);
  // Renders and estimates capture `c` into `frame` (either thread).
  Developed Develop(const Capture& c, CapturedFrame* frame);
  // Bookkeeping of a developed capture (calling thread): timings, the planner, the queue.
  void Complete(const Developed& d, const Capture& c);
  TimeUs ReleaseTime(const Capture& c) const;
  // Waits for the capture developing on the second thread and completes it.
  void Collect();

  CameraViewpoint viewpoint_;
  int camera_;
  bool keep_depth_mask_;
  cam::Renderer renderer_;
  std::unique_ptr<Estimator> estimator_;
  model::KinematicsData kin_;
  RoiPlanner roi_;
  bool overlap_;

  double gain_ = 1.0;  // auto-exposure: the gain of the next capture
  std::int64_t capture_index_ = 0;
  Capture capture_;     // being taken
  Capture developing_;  // on the second thread (overlap)
  CapturedFrame developing_frame_;
  std::future<Developed> pending_;

  std::deque<CameraMeasurement> queue_;
  CapturedFrame frame_;
  CameraTimings timings_;
};

}  // namespace vfg::cosim
