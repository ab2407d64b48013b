#pragma once
// The object's pose from several calibrated cameras at once: one fit over the tag corners that
// passed each camera's image gates (PoseEstimator::GateTags), in the world frame, with the gates
// of a single camera's estimate (pose_estimator.h) applied to the joint result.
//
// Method. Every gated tag's two IPPE solutions, taken into the world through its camera's pose
// X_WC, seed candidates scored on all corners of all views; the best is refined by
// Levenberg-Marquardt over all corners (the pose perturbed as R <- Exp(w) R, x <- x + v in the
// world), each tag's corners weighted by 1 / the noise its edge verifier measured on them (the
// largest of pose.corner_noise_px, the edges' spread and their offset at the corners: a tag seen
// at a grazing angle from one camera counts less than a frontal one from another; unweighted,
// fig4's two-camera rig gave a worse attitude than the front camera alone). While one tag, or all
// corners together, fit worse than their gates, the tag that disagrees most is dropped and the fit
// repeated. The planar ambiguity (a second distinct candidate fitting about as well), the predicted
// precision (covariance from the stacked Jacobians of all views) and the consistency with the
// previous estimate follow as for one camera. Each view's outcome says which of its tags were used,
// or why it gave nothing.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "camera/camera_model.h"
#include "camera/vision/pose_estimator.h"

namespace vfg::cam {

/// One camera's share of a joint fit.
struct PoseView {
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  Intrinsics intrinsics;  ///< the gated tags' pixels are undistorted: K only
  GatedTags gated;
};

/// What one view gave to the fit.
struct ViewOutcome {
  std::vector<int> tag_ids;  ///< its tags used in the accepted fit, ascending (empty: none)
  /// RMS reprojection error of its used corners under the joint pose [px] (0 when none used).
  double rms_px = 0.0;
  /// Why it gave nothing: its own gates' reason, or kReprojectionError when its tags were
  /// dropped by the fit (only meaningful with tag_ids empty).
  UnavailableReason reason = UnavailableReason::kNoTag;
};

struct MultiViewPose {
  /// The joint measurement (X_WO set; X_CO relative to the first view that contributed), or
  /// Unavailable with the joint fit's reason.
  PoseResult result;
  std::vector<ViewOutcome> views;  ///< one per view, in order
};

/// Joint pose from `views` captured at `t_capture_us` under `config`'s gates; updates `state`
/// (world-frame previous estimate) when accepted.
[[nodiscard]] MultiViewPose EstimateMultiView(const PoseEstimatorConfig& config,
                                              std::span<const PoseView> views, TimeUs t_capture_us,
                                              PoseEstimatorState* state);

}  // namespace vfg::cam
