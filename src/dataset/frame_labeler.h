#pragma once
// Labels of one camera frame: the BOP images and ground truth (object-only render for `mask`,
// the frame's own instance mask for `mask_visib`, 16-bit depth, the gt_info counts and boxes),
// each tag's ground truth and what the detector made of it, the pose estimate's outcome, the
// fingertip contacts and the controller's mode. README.md in this folder defines every field.
//
// One FrameLabeler per thread (it owns renderers and scratch images, reused frame to frame).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "camera/render/renderer.h"
#include "camera/render/scene.h"
#include "camera/tag_layout.h"
#include "camera/tag_visibility.h"
#include "control/controller.h"
#include "cosim/camera_rig.h"
#include "dataset/bop_format.h"
#include "dataset/dataset_config.h"
#include "sim/simulation.h"

namespace vfg::dataset {

/// scene_gt_info.json's entry (BOP's definitions; bbox = [x, y, w, h] with w = x_max - x_min as
/// the toolkit computes it, [-1, -1, -1, -1] when no pixel is visible).
struct GtInfo {
  std::int64_t px_count_all = 0;    ///< silhouette pixels, the part outside the image included
  std::int64_t px_count_valid = 0;  ///< silhouette pixels in the image with depth > 0
  std::int64_t px_count_visib = 0;  ///< visible silhouette pixels (mask_visib)
  double visib_fract = 0.0;         ///< px_count_visib / px_count_all (0 if px_count_all = 0)
  std::array<int, 4> bbox_obj{-1, -1, -1, -1};
  std::array<int, 4> bbox_visib{-1, -1, -1, -1};
};

/// A box of pixel coordinates, grown point by point.
struct PixelBox {
  int x_min = std::numeric_limits<int>::max(), y_min = std::numeric_limits<int>::max();
  int x_max = std::numeric_limits<int>::min(), y_max = std::numeric_limits<int>::min();
  void Add(int x, int y) {
    x_min = std::min(x_min, x);
    x_max = std::max(x_max, x);
    y_min = std::min(y_min, y);
    y_max = std::max(y_max, y);
  }
  /// BOP's calc_2d_bbox: [x_min, y_min, x_max - x_min, y_max - y_min].
  std::array<int, 4> Bop() const { return {x_min, y_min, x_max - x_min, y_max - y_min}; }
};

/// Outcome names (README.md, "Detector outcomes").
namespace outcome {
inline constexpr const char* kCorrect = "correct";
inline constexpr const char* kCorrupted = "corrupted";
inline constexpr const char* kWrong = "wrong";
inline constexpr const char* kMissed = "missed";
inline constexpr const char* kFalsePositive = "false_positive";
inline constexpr const char* kNotVisible = "not_visible";
inline constexpr const char* kNone = "none";
/// A record-only camera's frame (cameras of a rig with role: record): nothing was estimated.
inline constexpr const char* kNotEstimated = "not_estimated";
}  // namespace outcome

/// One detection of the tag detector, judged against the ground truth.
struct DetectionLabel {
  cam::TagDetection detection;
  /// correct | corrupted (the tag's id, pose error above a threshold) | wrong (on another tag,
  /// decoded as a different id) | false_positive (on no tag of the layout).
  std::string outcome;
  int on_tag = -1;  ///< id of the layout tag under the detection's centre (-1: none)
  /// Against the layout tag with the detection's id (NaN when that tag is behind the camera or
  /// not in the layout): RMS distance of the corners to the true ones [px], and the error of the
  /// single-tag pose (IPPE, the solution nearer the truth) [mm], [deg].
  double corner_rms_error_px = 0.0;
  double translation_error_mm = 0.0;
  double rotation_error_deg = 0.0;
  bool used_in_pose = false;    ///< its corners went into the accepted object pose
  std::string rejected_reason;  ///< the gate that dropped it ("" if not rejected)
  double rejected_value = 0.0;
  std::string rejected_measure;
};

/// One tag of the layout: ground truth and the outcome.
struct TagLabel {
  cam::TagVisibility truth;
  /// correct | corrupted (detected with its id) | wrong (only seen as another id) | missed
  /// (visible enough to expect a detection, not detected) | not_visible.
  std::string outcome;
  int detection = -1;  ///< index into FrameLabels::detections of its id's detection (-1: none)
};

/// The pose estimate of the frame.
struct PoseLabel {
  /// correct | corrupted (pose error above a threshold) | false_positive (a pose while no tag
  /// was visible at all) | missed (no pose while a tag was visible enough) | none.
  std::string outcome;
  bool available = false;
  std::string reason;  ///< why not available (cam::ToString)
  std::string detail;
  std::optional<cam::ObjectPoseMeasurement> measurement;
  Eigen::Isometry3d X_CM_estimated = Eigen::Isometry3d::Identity();  ///< model frame M
  double translation_error_mm = 0.0;                                 ///< of M's origin
  double rotation_error_deg = 0.0;
};

/// Everything written for one frame. The images belong to the labeler and stay valid until its
/// next Label call.
struct FrameLabels {
  std::string camera;                               ///< the camera's name in the rig
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();  ///< its camera matrix (scene_camera's cam_K)
  std::int64_t camera_frame = 0;
  double t_capture_s = 0.0;
  Eigen::Isometry3d X_CW = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_CM = Eigen::Isometry3d::Identity();  ///< the object's model frame
  GtInfo info;
  std::vector<TagLabel> tags;
  std::vector<DetectionLabel> detections;
  PoseLabel pose;
  control::ControlMode mode = control::ControlMode::kGraspOnly;  ///< controller mode
  std::vector<sim::ContactState> contacts;  ///< per fingertip, at the frame's completion
  const cv::Mat* rgb = nullptr;             ///< CV_8UC3 B G R, as the detector saw it
  cv::Mat depth;                            ///< CV_16UC1, depth [mm] / depth_scale, 0 = none
  cv::Mat mask;                             ///< CV_8UC1, 255 on the object's silhouette
  cv::Mat mask_visib;                       ///< CV_8UC1, 255 where the object is seen
};

class FrameLabeler {
 public:
  /// `tags` as the layout file gives them (the mesh file's frame; cosim::TagsInBodyFrame).
  FrameLabeler(const cam::CameraConfig& camera, const model::RigidObjectModel& object,
               const cam::TagLayout& tags, const BopModel& bop_model, const DatasetConfig& config);
  /// For camera `setup` of a rig: its name goes into the labels, and a record-only camera's
  /// frames get the outcome not_estimated where a missed pose or tag would be.
  FrameLabeler(const cosim::CameraSetup& setup, const model::RigidObjectModel& object,
               const BopModel& bop_model, const DatasetConfig& config);
  ~FrameLabeler();

  /// Labels `frame` (rendered with depth and mask). `contacts` and `mode` are the simulation's
  /// and the controller's at the frame's completion.
  const FrameLabels& Label(const cosim::CapturedFrame& frame, control::ControlMode mode,
                           const std::vector<sim::ContactState>& contacts);

  /// Frames whose object reached beyond the image border.
  std::int64_t truncated_frames() const { return truncated_frames_; }

 private:
  void RenderSilhouette(const cosim::CapturedFrame& frame, const Eigen::Isometry3d& X_CO);
  void ComputeBopImages(const cv::Mat& depth_m, const cv::Mat& ids);
  void LabelTags(const cosim::CapturedFrame& frame, const Eigen::Isometry3d& X_CO);
  void LabelPose(const cosim::CapturedFrame& frame);

  cam::CameraConfig camera_;
  std::string name_ = "camera";  // `camera:` is the rig of one camera named "camera"
  bool estimates_ = true;
  cam::TagLayout tags_;
  BopModel bop_;
  OutcomeThresholds thresholds_;
  double depth_scale_;
  std::vector<Eigen::Vector3d> hull_O_;  ///< the mesh's vertices (body frame)
  cam::Scene alone_;                     ///< the object and its tags, nothing else
  cam::Renderer renderer_;
  cam::RenderedFrame alone_frame_;  ///< the object alone (its mask is the silhouette)
  std::int64_t outside_count_ = 0;  ///< silhouette pixels outside the image
  PixelBox outside_box_;
  std::int64_t truncated_frames_ = 0;
  FrameLabels labels_;
};

}  // namespace vfg::dataset
