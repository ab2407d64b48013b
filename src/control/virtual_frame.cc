#include "control/virtual_frame.h"

#include "core/rotation.h"

namespace vfg::control {

VirtualFrameKind ParseVirtualFrameKind(const std::string& name, bool* ok) {
  *ok = true;
  if (name == "positions") return VirtualFrameKind::kFingertipPositions;
  if (name == "attitudes") return VirtualFrameKind::kFingertipAttitudes;
  *ok = false;
  return VirtualFrameKind::kFingertipPositions;
}

const char* ToString(VirtualFrameKind kind) {
  return kind == VirtualFrameKind::kFingertipPositions ? "positions" : "attitudes";
}

Eigen::Matrix3d VirtualAttitudeFromPositions(const model::KinematicsData& kin) {
  const Eigen::Vector3d x1 = kin.X_WT[0].translation(), x2 = kin.X_WT[1].translation(),
                        x3 = kin.X_WT[2].translation();
  Eigen::Matrix3d R;
  R.col(0) = (x2 - x3).normalized();
  R.col(1) = (x3 - x1).cross(x2 - x1).normalized();
  R.col(2) = R.col(0).cross(R.col(1));
  return R;
}

VirtualFrameAnchor AnchorVirtualFrame(const model::KinematicsData& kin) {
  VirtualFrameAnchor a;
  a.R_vir = VirtualAttitudeFromPositions(kin);
  for (const Eigen::Isometry3d& X : kin.X_WT) a.R_tip.push_back(X.linear());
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
