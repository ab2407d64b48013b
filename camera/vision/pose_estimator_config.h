#pragma once
// The pose estimator's gates and thresholds (the vision file's `pose:` mapping) and the reasons
// a gate gives for refusing a tag or a measurement. Below both the one-camera estimator
// (pose_estimator.h) and the gates it shares with the joint fit (pose_gates.h).

#include "core/config_node.h"
#include "core/enum_names.h"
#include "core/field_list.h"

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

}  // namespace vfg::cam
