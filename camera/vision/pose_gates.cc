#include "camera/vision/pose_gates.h"

#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "core/config_node.h"
#include "core/rotation.h"

namespace vfg::cam {

bool CandidatesAmbiguous(const PoseEstimatorConfig& g, double best_rms, double second_rms) {
  return second_rms < g.ambiguity_ratio * std::max(best_rms, g.corner_noise_px);
}

std::optional<GateFailure> UnresolvedAmbiguity(const PoseEstimatorConfig& g,
                                               const std::string& tags, double apart_deg,
                                               double best_rms, double second_rms) {
  if (apart_deg <= g.max_unresolved_ambiguity_deg) return std::nullopt;
  return GateFailure{
      UnavailableReason::kAmbiguous,
      fmt::format("tags [{}]: two poses {} deg apart fit equally well (RMS {} vs {} px) and "
                  "there is no previous estimate",
                  tags, vfg::FormatNumber(apart_deg), vfg::FormatNumber(best_rms),
                  vfg::FormatNumber(second_rms))};
}

std::optional<GateFailure> FitAndPrecision(const PoseEstimatorConfig& g, const std::string& tags,
                                           double rms, double sigma_t_m, double sigma_r_rad) {
  if (rms > g.max_reprojection_rms_px)
    return GateFailure{
        UnavailableReason::kReprojectionError,
        fmt::format("tags [{}]: RMS reprojection error {} px > {} px", tags, vfg::FormatNumber(rms),
                    vfg::FormatNumber(g.max_reprojection_rms_px))};
  if (!(sigma_t_m > g.max_translation_sigma_m || Degrees(sigma_r_rad) > g.max_rotation_sigma_deg))
    return std::nullopt;
  return GateFailure{
      UnavailableReason::kImprecise,
      fmt::format("tags [{}]: predicted 1-sigma error {} mm, {} deg (allowed {} mm, {} deg)", tags,
                  vfg::FormatNumber(1000.0 * sigma_t_m), vfg::FormatNumber(Degrees(sigma_r_rad)),
                  vfg::FormatNumber(1000.0 * g.max_translation_sigma_m),
                  vfg::FormatNumber(g.max_rotation_sigma_deg))};
}

std::optional<GateFailure> ConsistencyJump(const PoseEstimatorConfig& g, const std::string& tags,
                                           double moved_m, double turned_deg, double dt_s) {
  const PoseEstimatorConfig::Consistency& c = g.consistency;
  const double max_moved = c.max_translation_m + c.max_speed_m_s * dt_s;
  const double max_turned = c.max_rotation_deg + c.max_angular_speed_deg_s * dt_s;
  if (!(moved_m > max_moved || turned_deg > max_turned)) return std::nullopt;
  return GateFailure{
      UnavailableReason::kInconsistentJump,
      fmt::format("tags [{}]: moved {} m and turned {} deg in {} s (allowed {} m, {} deg)", tags,
                  vfg::FormatNumber(moved_m), vfg::FormatNumber(turned_deg),
                  vfg::FormatNumber(dt_s), vfg::FormatNumber(max_moved),
                  vfg::FormatNumber(max_turned))};
}

std::pair<double, double> PoseSigmaFromNormalMatrix(const Eigen::Matrix<double, 6, 6>& JtJ,
                                                    double sigma_px) {
  const Eigen::Matrix<double, 6, 6> cov =
      sigma_px * sigma_px * JtJ.completeOrthogonalDecomposition().pseudoInverse();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> rot(cov.topLeftCorner<3, 3>());
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> pos(cov.bottomRightCorner<3, 3>());
  return {std::sqrt(std::max(0.0, pos.eigenvalues().maxCoeff())),
          std::sqrt(std::max(0.0, rot.eigenvalues().maxCoeff()))};
}

}  // namespace vfg::cam
