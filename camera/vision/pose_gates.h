#pragma once
// The gates that act on a fitted object pose, shared by the one-camera estimator
// (pose_estimator.h) and the joint fit over several cameras (multi_view_pose.h): the planar
// ambiguity left unresolved, the overall fit, the predicted precision and the consistency with
// the previous estimate. Each returns the reason and the detail an Unavailable carries, or
// nothing when the pose passes; `tags` names the tags fitted in the detail ("1, 4" or "0:1, 1:4").

#include <Eigen/Core>
#include <optional>
#include <string>
#include <utility>

#include "camera/vision/pose_estimator_config.h"

namespace vfg::cam {

struct GateFailure {
  UnavailableReason reason = UnavailableReason::kNoTag;
  std::string detail;
};

/// True when a second candidate with RMS `second_rms` fits about as well as the best (`best_rms`).
bool CandidatesAmbiguous(const PoseEstimatorConfig& g, double best_rms, double second_rms);

/// Two candidates `apart_deg` apart fit equally well and no previous estimate tells them apart:
/// refused when they differ by more than max_unresolved_ambiguity_deg.
std::optional<GateFailure> UnresolvedAmbiguity(const PoseEstimatorConfig& g,
                                               const std::string& tags, double apart_deg,
                                               double best_rms, double second_rms);

/// The overall RMS reprojection error, then the predicted 1-sigma errors of the object origin
/// [m] and orientation [rad].
std::optional<GateFailure> FitAndPrecision(const PoseEstimatorConfig& g, const std::string& tags,
                                           double rms, double sigma_t_m, double sigma_r_rad);

/// The pose moved `moved_m` and turned `turned_deg` in `dt_s` since the previous estimate.
std::optional<GateFailure> ConsistencyJump(const PoseEstimatorConfig& g, const std::string& tags,
                                           double moved_m, double turned_deg, double dt_s);

/// Worst-direction 1-sigma errors of position [m] and orientation [rad] from the normal matrix
/// J^T J of a pose perturbation (w, v) (rotation first) and a corner noise of `sigma_px`.
std::pair<double, double> PoseSigmaFromNormalMatrix(const Eigen::Matrix<double, 6, 6>& JtJ,
                                                    double sigma_px);

}  // namespace vfg::cam
