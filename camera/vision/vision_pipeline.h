#pragma once
// The vision half of the camera: image -> AprilTag detections -> object pose or "unavailable".
// One VisionConfig (YAML) holds the detector settings and the pose gates.
//
// YAML layout (every key optional; defaults in tag_detector.h and pose_estimator.h):
//   detector: {family, threads, decimate, sigma, refine_edges, decode_sharpening,
//              max_bits_corrected}
//   pose: {max_hamming, min_decision_margin, min_tag_side_px, min_border_distance_px,
//          max_tag_reprojection_rms_px, max_reprojection_rms_px, ambiguity_ratio,
//          corner_noise_px, max_unresolved_ambiguity_deg,
//          consistency: {window_s, max_translation_m, max_speed_m_s, max_rotation_deg,
//                        max_angular_speed_deg_s}}

#include <filesystem>
#include <optional>
#include <vector>

#include "camera/camera_model.h"
#include "camera/tag_layout.h"
#include "camera/vision/pose_estimator.h"
#include "camera/vision/tag_detector.h"
#include "camera/vision/tag_verifier.h"
#include "core/config_node.h"

namespace vfg::cam {

/// Detector settings and pose gates.
struct VisionConfig {
  DetectorConfig detector;
  PoseEstimatorConfig pose;

  template <class Self, class V>
  static void Fields(Self& s, V& v) {
    v.Section("detector", s.detector);
    v.Section("pose", s.pose);
  }
  /// Loads and validates a vision config file (each file read once per process).
  static VisionConfig LoadFile(const std::filesystem::path& file);
};

/// Detector, photometric verifier and pose estimator for one camera and one tagged object.
/// Not thread-safe.
class VisionPipeline {
 public:
  VisionPipeline(const VisionConfig& config, const CameraConfig& camera, const TagLayout& layout);

  /// Object pose in `image` (8-bit grey, or B G R colour as the renderer gives it; distorted by
  /// the camera model) captured at `t_capture_us`; X_WC, when given, adds X_WO. A detector
  /// failure comes back as Unavailable{kDetectorFailure}. Updates `state` as
  /// PoseEstimator::Estimate does.
  ///
  /// `image` may hold only a region of the camera's image, with its top-left pixel at `origin`
  /// (a region of interest): it is placed on a mid-grey canvas of the whole image's size, so
  /// that detection, verification, the gates and the pose work in the whole image's coordinates
  /// and, for tags at least a few threshold tiles (8 px at decimate 2) inside the region,
  /// compute exactly what they would on the whole image (the library's arithmetic depends on
  /// absolute pixel coordinates: on the bare crop, corners differed in the 9th digit). The flat
  /// canvas costs the detector little (its tiles have no contrast and are skipped).
  [[nodiscard]] PoseResult Process(const cv::Mat& image, TimeUs t_capture_us,
                                   const std::optional<Eigen::Isometry3d>& X_WC,
                                   PoseEstimatorState* state, cv::Point origin = {});

  /// Detections of the last Process call (empty after a detector failure), in the camera
  /// image's coordinates.
  const std::vector<TagDetection>& detections() const { return detections_; }
  /// Wall time of the last Process call: detection (grey conversion, apriltag, edge
  /// verification) and pose estimation [s].
  double last_detect_seconds() const { return detect_s_; }
  double last_pose_seconds() const { return pose_s_; }
  const PoseEstimator& estimator() const { return estimator_; }

 private:
  Intrinsics camera_;
  TagDetector detector_;
  TagEdgeVerifier verifier_;
  PoseEstimator estimator_;
  std::vector<TagDetection> detections_;
  cv::Mat grey_, canvas_;
  double detect_s_ = 0.0, pose_s_ = 0.0;
};

}  // namespace vfg::cam
