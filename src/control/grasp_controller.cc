#include "control/grasp_controller.h"

#include <numeric>

namespace vfg::control {

Eigen::Vector3d FingertipCentroid(const model::KinematicsData& kin) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const Eigen::Isometry3d& X : kin.X_WT) sum += X.translation();
  return sum / static_cast<double>(kin.X_WT.size());
}

Eigen::Vector3d AttitudeError(const Eigen::Matrix3d& R, const Eigen::Matrix3d& R_d) {
  return R.col(0).cross(R_d.col(0)) + R.col(1).cross(R_d.col(1)) + R.col(2).cross(R_d.col(2));
}

void ComputeGraspTorques(const GraspGains& gains, const model::KinematicsData& kin,
                         const Eigen::VectorXd& qd, const ControlTarget& target,
                         ControlTorques* out) {
  const Eigen::Index n = qd.size();
  if (out->u.size() != n) {
    out->u.resize(n);
    out->u_s.resize(n);
    out->u_p.resize(n);
    out->u_o.resize(n);
  }
  const double sum_r = std::accumulate(gains.radii.begin(), gains.radii.end(), 0.0);
  out->x_c = FingertipCentroid(kin);

  // (12): each fingertip pulled toward x_c, minus joint damping.
  out->u_s = -gains.damping.cwiseProduct(qd);
  for (std::size_t j = 0; j < kin.X_WT.size(); ++j)
    out->u_s.noalias() +=
        (gains.f_d / sum_r) * kin.J_tip[j].transpose() * (out->x_c - kin.X_WT[j].translation());

  // (14)/(17) and (15)/(19): the same position and attitude errors applied through every finger.
  const Eigen::Vector3d e_p = gains.K_p * (target.goal_position - target.position);
  const Eigen::Vector3d e_o = gains.K_o * AttitudeError(target.attitude, target.goal_attitude);
  out->u_p.setZero();
  out->u_o.setZero();
  for (std::size_t j = 0; j < kin.X_WT.size(); ++j) {
    out->u_p.noalias() += kin.J_tip[j].transpose() * e_p;
    out->u_o.noalias() += kin.J_omega[j].transpose() * e_o;
  }
  out->u = out->u_s + out->u_p + out->u_o;
}

}  // namespace vfg::control
