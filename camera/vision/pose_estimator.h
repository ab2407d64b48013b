#pragma once
// Object pose from AprilTag detections: gates each tag, undistorts its corners, solves one PnP
// over every usable tag of the object's layout and says honestly when it cannot.
//
// Frames: C is the camera (OpenCV: x right, y down, z forward), O the object (tag_layout.h), W the
// world. The estimator is a const description (config, camera, layout) plus an explicit
// PoseEstimatorState that the caller owns, so a run can be replayed from its inputs.
//
// Method. One usable tag: IPPE_SQUARE gives both planar-pose solutions; if their reprojection
// errors are too close to call (near-frontal or small tags) the one nearer the previous estimate
// wins, and without one the measurement is only accepted when the two solutions differ little.
// Several tags: every tag's two IPPE solutions seed candidates for the object pose, each scored
// on all corners; the best is refined by Levenberg-Marquardt over all corners, tags that disagree
// with the others are dropped and the fit repeated. Before the pose, each tag must pass image
// gates and the photometric check of tag_verifier.h; after it, the predicted precision (pose
// covariance) and the consistency with the previous estimate are gated. See README.md.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <variant>
#include <vector>

#include "camera/camera_model.h"
#include "camera/tag_layout.h"
#include "camera/vision/pose_estimator_config.h"
#include "camera/vision/tag_detector.h"
#include "core/time.h"

namespace vfg::cam {

/// A detected layout tag that was not used, and the value that failed its gate.
struct TagRejection {
  int id = -1;
  UnavailableReason reason = UnavailableReason::kNoTag;
  /// The measured value and what it is ("decision margin", "edge support", ...).
  double value = 0.0;
  const char* measure = "";
};

/// How the planar-pose ambiguity was settled.
enum class AmbiguityResolution {
  kNone,              ///< one candidate clearly fitted best
  kPreviousEstimate,  ///< the candidate nearer the previous estimate was taken
  kUnresolved,        ///< candidates fitted equally well but differed little; best fit taken
};

/// An accepted object-pose measurement.
struct ObjectPoseMeasurement {
  TimeUs t_capture_us = 0;
  Eigen::Isometry3d X_CO = Eigen::Isometry3d::Identity();
  /// X_WC * X_CO when the caller gave X_WC.
  std::optional<Eigen::Isometry3d> X_WO;
  /// Tags whose corners were used, ascending, and their decision margins.
  std::vector<int> tag_ids;
  std::vector<double> decision_margins;
  /// RMS reprojection error over all corners used [px, undistorted image].
  double reprojection_rms_px = 0.0;
  /// Predicted 1-sigma error (worst direction) of the object origin [m] and orientation [deg].
  double translation_sigma_m = 0.0;
  double rotation_sigma_deg = 0.0;
  /// True when two poses explained the corners about equally well (see `resolution`).
  bool ambiguous = false;
  AmbiguityResolution resolution = AmbiguityResolution::kNone;
  /// Layout tags that were detected but not used.
  std::vector<TagRejection> rejected;
};

/// No measurement for this image, and why.
struct Unavailable {
  TimeUs t_capture_us = 0;
  UnavailableReason reason = UnavailableReason::kNoTag;
  /// Human-readable specifics (which tag, which value, which gate).
  std::string detail;
  std::vector<TagRejection> rejected;
};

/// Either a measurement or an explicit "unavailable": callers must look at which it is.
using PoseResult = std::variant<ObjectPoseMeasurement, Unavailable>;

/// The measurement in `r`, or nullptr when unavailable.
inline const ObjectPoseMeasurement* Measurement(const PoseResult& r) {
  return std::get_if<ObjectPoseMeasurement>(&r);
}

/// A layout tag of one image that passed the image gates (size, edges, decoding): its corners in
/// the undistorted image (camera matrix K) and in the object frame, for a fit over several views.
struct GatedTag {
  int id = -1;
  double size_m = 0.0;
  Eigen::Isometry3d X_OT = Eigen::Isometry3d::Identity();  ///< the tag's frame in the object
  double decision_margin = 0.0;
  double edge_noise_px = 0.0;  ///< the verifier's spread of edge positions (0 if not verified)
  /// The verifier's largest distance between a detected edge and the image's step at its ends
  /// (EdgeCheck::max_offset_px; 0 if not verified): how far off its corners may be.
  double corner_offset_px = 0.0;
  std::array<Eigen::Vector2d, 4> ideal;  ///< undistorted pixels
  std::array<Eigen::Vector3d, 4> p_O;    ///< the same corners in the object frame
};

/// The gated tags of one image, the tags rejected on the way and, when none passed, why (what
/// Estimate would report).
struct GatedTags {
  std::vector<GatedTag> tags;
  std::vector<TagRejection> rejected;
  std::optional<Unavailable> none;
};

/// What the estimator remembers between images (owned by the caller).
struct PoseEstimatorState {
  struct Accepted {
    TimeUs t_capture_us = 0;
    Eigen::Isometry3d X_CO = Eigen::Isometry3d::Identity();
    std::optional<Eigen::Isometry3d> X_WO;
  };
  /// Last accepted measurement, if any.
  std::optional<Accepted> last;
  /// Images processed and measurements accepted.
  std::int64_t images = 0;
  std::int64_t accepted = 0;
};

/// Estimates the object's pose from the detections in one image.
class PoseEstimator {
 public:
  /// Validates `config`; keeps copies of the camera's intrinsics/distortion and the layout.
  PoseEstimator(const PoseEstimatorConfig& config, const CameraConfig& camera,
                const TagLayout& layout);

  /// Pose of the object from `detections` (as TagDetector reports them) of an image captured at
  /// `t_capture_us`. With X_WC the measurement also carries X_WO. Updates `state` (the previous
  /// estimate only when a measurement is accepted).
  [[nodiscard]] PoseResult Estimate(std::span<const TagDetection> detections, TimeUs t_capture_us,
                                    const std::optional<Eigen::Isometry3d>& X_WC,
                                    PoseEstimatorState* state) const;

  /// Only the image gates of Estimate (its first two stages) on `detections`: the tags a fit
  /// over several cameras uses from this one (multi_view_pose.h).
  [[nodiscard]] GatedTags GateTags(std::span<const TagDetection> detections,
                                   TimeUs t_capture_us) const;

  const PoseEstimatorConfig& config() const { return config_; }
  const Intrinsics& intrinsics() const { return intrinsics_; }
  const TagLayout& layout() const { return layout_; }

 private:
  PoseEstimatorConfig config_;
  Intrinsics intrinsics_;
  Distortion distortion_;
  TagLayout layout_;
};

}  // namespace vfg::cam
