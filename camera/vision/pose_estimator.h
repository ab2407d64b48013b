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
#include "camera/vision/tag_detector.h"
#include "core/config_node.h"
#include "core/enum_names.h"
#include "core/field_list.h"
#include "core/time.h"

namespace vfg::cam {

/// Gates and thresholds (YAML mapping `pose`, all keys optional). Pixel thresholds are in the
/// undistorted image (camera matrix K, no distortion).
struct PoseEstimatorConfig {
  /// Largest number of corrected bits accepted in a decoded tag.
  int max_hamming = 0;
  /// Smallest accepted decision margin [grey levels].
  double min_decision_margin = 25.0;
  /// Smallest accepted edge of a tag's black square [px].
  double min_tag_side_px = 12.0;
  /// Tags with a corner closer than this to the image border are rejected [px] (a tag cut by
  /// the border can still decode, with wrong corners).
  double min_border_distance_px = 3.0;
  /// Photometric check of each tag (EdgeCheck, filled by TagEdgeVerifier): with `verify_edges`
  /// a tag is used only if it was verified and passes all of the following.
  bool verify_edges = true;
  /// Smallest fraction of samples along every edge that show a clear black-to-white step.
  double min_edge_support = 0.9;
  /// Smallest median step height [grey levels].
  double min_edge_contrast = 20.0;
  /// Largest distance of a detected edge from the image's step, at its ends [px].
  double max_edge_offset_px = 0.5;
  /// Largest distance of one edge sample's step from the straight line along its edge [px].
  double max_edge_residual_px = 0.6;
  /// The two tolerances above grow with the image noise measured on the tag (the spread sigma of
  /// the samples' steps): to this many sigma for a sample, half as many for an edge's end.
  double edge_noise_sigmas = 5.0;
  /// Largest number of pattern cells that do not read clearly as the decoded id's pattern.
  int max_cell_mismatches = 0;
  /// Largest RMS reprojection error of one tag's corners under the object pose [px]; in a
  /// multi-tag fit, tags above it are dropped as inconsistent with the others.
  double max_tag_reprojection_rms_px = 1.0;
  /// Largest RMS reprojection error over all corners used [px].
  double max_reprojection_rms_px = 0.8;
  /// Predicted precision: the pose covariance from the corners' Jacobian with a corner noise of
  /// the largest of corner_noise_px, the RMS reprojection error and the edge-noise spread the
  /// verifier measured on the tags used (EdgeCheck::residual_sigma_px: grows with pixel noise
  /// and blur). A measurement whose 1-sigma error of the object origin (worst direction) or
  /// orientation exceeds these is "imprecise".
  double max_translation_sigma_m = 0.0025;
  double max_rotation_sigma_deg = 1.5;
  /// Two candidate poses are "ambiguous" when the second's RMS error is below this multiple of
  /// max(best RMS, corner_noise_px).
  double ambiguity_ratio = 3.0;
  /// Corner noise floor used in the ambiguity test and the predicted precision [px].
  double corner_noise_px = 0.1;
  /// Without a previous estimate an ambiguous pose is accepted (and flagged) only if the two
  /// candidates' rotations differ by at most this [deg]; otherwise it is "unavailable".
  double max_unresolved_ambiguity_deg = 5.0;

  /// Consistency with the previous accepted estimate, applied while it is at most `window_s` old:
  /// the pose may move by max_translation_m + max_speed_m_s * dt and turn by
  /// max_rotation_deg + max_angular_speed_deg_s * dt. Compared in the world frame when X_WC is
  /// known for both, else in the camera frame.
  struct Consistency {
    double window_s = 0.5;
    double max_translation_m = 0.02;
    double max_speed_m_s = 1.0;
    double max_rotation_deg = 5.0;
    double max_angular_speed_deg_s = 180.0;

    template <class Self, class V>
    static void Fields(Self& s, V& v) {
      v("window_s", s.window_s, Between(0, 60, "s").Seconds().Note("0 turns the check off"));
      v("max_translation_m", s.max_translation_m, AboveUpTo(0, 10, "m"));
      v("max_speed_m_s", s.max_speed_m_s, Between(0, 100, "m/s"));
      v("max_rotation_deg", s.max_rotation_deg, AboveUpTo(0, 180, "deg"));
      v("max_angular_speed_deg_s", s.max_angular_speed_deg_s, Between(0, 36000, "deg/s"));
    }
  } consistency;

  /// The field list (core/field_list.h): the vision file's `pose:` keys and their ranges.
  template <class Self, class V>
  static void Fields(Self& s, V& v) {
    v("max_hamming", s.max_hamming, Between(0, 3));
    v("min_decision_margin", s.min_decision_margin, Between(0, 255, "grey levels"));
    v("min_tag_side_px", s.min_tag_side_px, Between(4, 4096, "px"));
    v("min_border_distance_px", s.min_border_distance_px, Between(0, 100, "px"));
    v("verify_edges", s.verify_edges);
    v("min_edge_support", s.min_edge_support, Between(0, 1));
    v("min_edge_contrast", s.min_edge_contrast, Between(0, 255, "grey levels"));
    v("max_edge_offset_px", s.max_edge_offset_px, AboveUpTo(0, 20, "px"));
    v("max_edge_residual_px", s.max_edge_residual_px, AboveUpTo(0, 20, "px"));
    v("edge_noise_sigmas", s.edge_noise_sigmas, Between(0, 20));
    v("max_cell_mismatches", s.max_cell_mismatches, Between(0, 100));
    v("max_tag_reprojection_rms_px", s.max_tag_reprojection_rms_px, AboveUpTo(0, 50, "px"));
    v("max_reprojection_rms_px", s.max_reprojection_rms_px, AboveUpTo(0, 50, "px"));
    v("max_translation_sigma_m", s.max_translation_sigma_m, AboveUpTo(0, 10, "m"));
    v("max_rotation_sigma_deg", s.max_rotation_sigma_deg, AboveUpTo(0, 180, "deg"));
    v("ambiguity_ratio", s.ambiguity_ratio, Between(1, 100));
    v("corner_noise_px", s.corner_noise_px, AboveUpTo(0, 10, "px"));
    v("max_unresolved_ambiguity_deg", s.max_unresolved_ambiguity_deg, Between(0, 180, "deg"));
    v.Section("consistency", s.consistency);
  }

  /// Throws vfg::Error naming the first invalid field ("pose.KEY = VALUE: reason").
  void Validate() const;
};

/// Reads `pose` settings; unknown keys and out-of-range values are ConfigErrors.
PoseEstimatorConfig ParsePoseEstimatorConfig(const vfg::ConfigNode& node);

/// Why a tag was not used, or why there is no measurement.
enum class UnavailableReason {
  kDetectorFailure,    ///< the detector itself failed (not the same as "no tag")
  kNoTag,              ///< no tag of the object's layout was detected
  kDuplicateTag,       ///< the same layout id was detected more than once
  kHamming,            ///< too many corrected bits
  kDecisionMargin,     ///< decision margin below the gate
  kImageBorder,        ///< tag touches the image border
  kTooFewPixels,       ///< tag too small in the image
  kEdgeCheck,          ///< the image does not show the tag where its corners say (occluded?)
  kReprojectionError,  ///< corners do not fit the pose (per tag or overall)
  kImprecise,          ///< the tags seen cannot give the pose precisely enough (predicted)
  kAmbiguous,          ///< two poses fit and nothing tells them apart
  kInconsistentJump,   ///< the pose jumped too far from the previous estimate
};

/// Stable lower-case names of the reasons ("decision_margin", ...), for logs and JSON.
inline constexpr EnumTable<UnavailableReason, 12> kUnavailableReasonNames = {
    {{UnavailableReason::kDetectorFailure, "detector_failure"},
     {UnavailableReason::kNoTag, "no_tag"},
     {UnavailableReason::kDuplicateTag, "duplicate_tag"},
     {UnavailableReason::kHamming, "hamming"},
     {UnavailableReason::kDecisionMargin, "decision_margin"},
     {UnavailableReason::kImageBorder, "image_border"},
     {UnavailableReason::kTooFewPixels, "too_few_pixels"},
     {UnavailableReason::kEdgeCheck, "edge_check"},
     {UnavailableReason::kReprojectionError, "reprojection_error"},
     {UnavailableReason::kImprecise, "imprecise"},
     {UnavailableReason::kAmbiguous, "ambiguous"},
     {UnavailableReason::kInconsistentJump, "inconsistent_jump"}}};
constexpr const auto& NamesOf(UnavailableReason) { return kUnavailableReasonNames; }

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
