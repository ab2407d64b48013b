#include "control/virtual_frame.h"

#include "core/rotation.h"

namespace vfg::control {

namespace {

Eigen::Matrix3d AttitudeFromPositions(const std::vector<Eigen::Isometry3d>& X_WT) {
  const Eigen::Vector3d x1 = X_WT[0].translation(), x2 = X_WT[1].translation(),
                        x3 = X_WT[2].translation();
  Eigen::Matrix3d R;
  R.col(0) = (x2 - x3).normalized();
  R.col(1) = (x3 - x1).cross(x2 - x1).normalized();
  R.col(2) = R.col(0).cross(R.col(1));
  return R;
}

Eigen::Vector3d Centroid(const std::vector<Eigen::Isometry3d>& X_WT) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& X : X_WT) c += X.translation();
  return c / static_cast<double>(X_WT.size());
}

}  // namespace

void VirtualFrameMotion(VirtualFrameKind kind, const FingertipSnapshot& then,
                        const std::vector<Eigen::Isometry3d>& now, Eigen::Vector3d* displacement,
                        Eigen::Matrix3d* rotation) {
  *displacement = Centroid(now) - Centroid(then.X_WT);
  if (kind == VirtualFrameKind::kFingertipPositions) {
    *rotation = AttitudeFromPositions(now) * AttitudeFromPositions(then.X_WT).transpose();
    return;
  }
  Eigen::Matrix3d mean = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < now.size(); ++i)
    mean += now[i].linear() * then.X_WT[i].linear().transpose();
  *rotation = ProjectToSO3(mean / static_cast<double>(now.size()));
}

Eigen::Matrix3d VirtualAttitudeFromPositions(const model::KinematicsData& kin) {
  return AttitudeFromPositions(kin.X_WT);
}

VirtualFrameAnchor AnchorVirtualFrame(const model::KinematicsData& kin) {
  VirtualFrameAnchor a;
  a.R_vir = VirtualAttitudeFromPositions(kin);
  for (const Eigen::Isometry3d& X : kin.X_WT) a.R_tip.push_back(X.linear());
  return a;
}

VirtualFrameAnchor AnchorAtLoss(VirtualFrameKind kind, const model::KinematicsData& kin,
                                const Eigen::Matrix3d& R_last) {
  VirtualFrameAnchor a = AnchorVirtualFrame(kin);
  if (kind == VirtualFrameKind::kFingertipAttitudesFromObject) a.R_vir = R_last;
  return a;
}

Eigen::Matrix3d VirtualAttitude(VirtualFrameKind kind, const model::KinematicsData& kin,
                                const VirtualFrameAnchor& anchor) {
  if (kind == VirtualFrameKind::kFingertipPositions) return VirtualAttitudeFromPositions(kin);
  Eigen::Matrix3d mean = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < kin.X_WT.size(); ++i)
    mean += kin.X_WT[i].linear() * anchor.R_tip[i].transpose();
  return ProjectToSO3(mean / static_cast<double>(kin.X_WT.size())) * anchor.R_vir;
}

}  // namespace vfg::control
