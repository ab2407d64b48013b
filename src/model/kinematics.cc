#include "model/kinematics.h"

namespace vfg::model {

KinematicsData::KinematicsData(const HandArmModel& model)
    : X_WB(model.num_dofs(), Eigen::Isometry3d::Identity()),
      axis_W(model.num_dofs(), Eigen::Vector3d::Zero()),
      X_WT(model.fingertips.size(), Eigen::Isometry3d::Identity()),
      J_tip(model.fingertips.size(), Matrix3X::Zero(3, model.num_dofs())),
      J_omega(model.fingertips.size(), Matrix3X::Zero(3, model.num_dofs())) {}

void ComputeKinematics(const HandArmModel& model, const Eigen::VectorXd& q, KinematicsData* data) {
  // Bodies in order (parents come first): X_WB = X_WP * X_PJ * Rot(axis, q).
  for (int i = 0; i < model.num_dofs(); ++i) {
    const Joint& j = model.joints[i];
    const Eigen::Isometry3d& X_WP =
        j.parent < 0 ? Eigen::Isometry3d::Identity() : data->X_WB[j.parent];
    Eigen::Isometry3d X_WJ = X_WP * j.X_PJ;
    data->axis_W[i] = X_WJ.linear() * j.axis;
    X_WJ.linear() = X_WJ.linear() * Eigen::AngleAxisd(q[i], j.axis).toRotationMatrix();
    data->X_WB[i] = X_WJ;
  }
  // Fingertip frames and Jacobians over each tip's chain (other columns stay zero).
  for (std::size_t f = 0; f < model.fingertips.size(); ++f) {
    const Fingertip& tip = model.fingertips[f];
    data->X_WT[f] = data->X_WB[tip.body] * tip.X_BT;
    const Eigen::Vector3d x = data->X_WT[f].translation();
    for (int k : tip.chain) {
      const Eigen::Vector3d& z = data->axis_W[k];
      data->J_tip[f].col(k) = z.cross(x - data->X_WB[k].translation());
      data->J_omega[f].col(k) = z;
    }
  }
}

Eigen::Vector3d BodyComWorld(const HandArmModel& model, const KinematicsData& data, int b) {
  return data.X_WB[b] * model.bodies[b].com_B;
}

double KineticEnergy(const HandArmModel& model, const KinematicsData& data,
                     const Eigen::VectorXd& qd) {
  double energy = 0.0;
  for (int b = 0; b < model.num_dofs(); ++b) {
    const Body& body = model.bodies[b];
    if (body.mass <= 0.0) continue;
    // Twist of the body from its ancestor joints.
    const Eigen::Vector3d c = BodyComWorld(model, data, b);
    Eigen::Vector3d v = Eigen::Vector3d::Zero(), w = Eigen::Vector3d::Zero();
    for (int k = b; k >= 0; k = model.joints[k].parent) {
      const Eigen::Vector3d& z = data.axis_W[k];
      w += z * qd[k];
      v += z.cross(c - data.X_WB[k].translation()) * qd[k];
    }
    const Eigen::Matrix3d& R = data.X_WB[b].linear();
    const Eigen::Vector3d w_B = R.transpose() * w;
    energy +=
        0.5 * body.mass * v.squaredNorm() + 0.5 * w_B.dot(body.inertia_diag.cwiseProduct(w_B));
  }
  return energy;
}

}  // namespace vfg::model
