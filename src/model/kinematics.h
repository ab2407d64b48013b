#pragma once
// Forward kinematics and fingertip Jacobians of the hand-arm (our own, independent of Bullet).
//
//   x_0i = p_WT(i)                 fingertip sphere centre in the world
//   J_0i : x_0i' = J_0i q'         3 x n, columns z_k x (x_0i - o_k) for joints k in tip i's chain
//   J_Oi : w_0i  = J_Oi q'         3 x n, columns z_k (the paper's J_Omega_i)
// z_k, o_k: world axis and origin of joint k. Columns of joints outside the chain are zero.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "model/hand_arm_model.h"

namespace vfg::model {

using Matrix3X = Eigen::Matrix<double, 3, Eigen::Dynamic>;

/// Results of ComputeKinematics; sized once for a model, then reused without allocation.
struct KinematicsData {
  explicit KinematicsData(const HandArmModel& model);

  std::vector<Eigen::Isometry3d> X_WB;  ///< body frames in the world
  std::vector<Eigen::Vector3d> axis_W;  ///< joint axes z_k in the world
  std::vector<Eigen::Isometry3d> X_WT;  ///< fingertip frames (origin x_0i, attitude R_0i)
  std::vector<Matrix3X> J_tip;          ///< J_0i, one per fingertip
  std::vector<Matrix3X> J_omega;        ///< J_Omega_i, one per fingertip
};

/// Fills `data` for joint angles q (size model.num_dofs()).
void ComputeKinematics(const HandArmModel& model, const Eigen::VectorXd& q, KinematicsData* data);

/// World position of body b's centre of mass (after ComputeKinematics).
Eigen::Vector3d BodyComWorld(const HandArmModel& model, const KinematicsData& data, int b);

/// Kinetic energy of the hand-arm [J] for velocities qd (after ComputeKinematics for q).
double KineticEnergy(const HandArmModel& model, const KinematicsData& data,
                     const Eigen::VectorXd& qd);

}  // namespace vfg::model
