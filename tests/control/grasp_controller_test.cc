// The controller's torques against a direct, element-wise evaluation of eqs. 12-15.

#include "control/grasp_controller.h"

#include <gtest/gtest.h>

#include <random>

#include "core/rotation.h"
#include "support/paper_fixture.h"

namespace vfg::control {
namespace {

Eigen::Vector3d Vee(const Eigen::Matrix3d& S) { return Eigen::Vector3d(S(2, 1), S(0, 2), S(1, 0)); }

TEST(GraspController, TorquesMatchADirectEvaluationOfEquations12To15) {
  const model::HandArmModel hand = testing::PaperHand();
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  // A hand-built state: arbitrary tip positions and Jacobians (not from FK).
  model::KinematicsData kin(hand);
  for (int f = 0; f < 3; ++f) {
    kin.X_WT[f].translation() = Eigen::Vector3d(g(rng), g(rng), g(rng)) * 0.2;
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 18; ++k) {
        kin.J_tip[f](r, k) = g(rng);
        kin.J_omega[f](r, k) = g(rng);
      }
  }
  GraspGains gains;
  gains.f_d = 10.0;
  gains.K_p = 4.762;
  gains.K_o = 0.238;
  gains.radii = {0.07, 0.06, 0.08};
  gains.damping = Eigen::VectorXd::LinSpaced(18, 0.001, 0.1);
  Eigen::VectorXd qd(18);
  for (int k = 0; k < 18; ++k) qd[k] = g(rng);
  ControlTarget target;
  target.position = Eigen::Vector3d(0.15, 0.5, 0.68);
  target.goal_position = Eigen::Vector3d(0.1, 0.5, 0.7);
  target.attitude = ExpSO3(Eigen::Vector3d(0.2, -0.1, 0.4));
  target.goal_attitude = ExpSO3(Eigen::Vector3d(-0.3, 0.5, 0.1));

  ControlTorques out;
  ComputeGraspTorques(gains, kin, qd, target, &out);

  // Direct evaluation, one joint at a time.
  Eigen::Vector3d x_c = Eigen::Vector3d::Zero();
  for (int f = 0; f < 3; ++f) x_c += kin.X_WT[f].translation() / 3.0;
  const double sum_r = 0.07 + 0.06 + 0.08;
  // e_o = vee(R_d R^T - R R_d^T) (an identity for sum_k r_k x r_kd).
  const Eigen::Matrix3d& R = target.attitude;
  const Eigen::Matrix3d& Rd = target.goal_attitude;
  const Eigen::Vector3d e_o = Vee(Rd * R.transpose() - R * Rd.transpose());
  for (int k = 0; k < 18; ++k) {
    double u_s = -gains.damping[k] * qd[k], u_p = 0, u_o = 0;
    for (int j = 0; j < 3; ++j)
      for (int a = 0; a < 3; ++a) {
        u_s += gains.f_d / sum_r * kin.J_tip[j](a, k) * (x_c[a] - kin.X_WT[j].translation()[a]);
        u_p += gains.K_p * kin.J_tip[j](a, k) * (target.goal_position[a] - target.position[a]);
        u_o += gains.K_o * kin.J_omega[j](a, k) * e_o[a];
      }
    EXPECT_NEAR(out.u_s[k], u_s, 1e-12);
    EXPECT_NEAR(out.u_p[k], u_p, 1e-12);
    EXPECT_NEAR(out.u_o[k], u_o, 1e-12);
    EXPECT_NEAR(out.u[k], u_s + u_p + u_o, 1e-12);
  }
  EXPECT_LT((out.x_c - x_c).norm(), 1e-15);
}

TEST(GraspController, GraspTermHasNoArmComponentAtTable3) {
  // sum_j J_0j^T (x_c - x_0j) vanishes on the arm joints (a pure squeeze).
  const model::HandArmModel hand = testing::PaperHand();
  model::KinematicsData kin(hand);
  model::ComputeKinematics(hand, testing::Table3Q(), &kin);
  GraspGains gains;
  gains.radii = {0.07, 0.07, 0.07};
  gains.damping = Eigen::VectorXd::Zero(18);
  ControlTorques out;
  ComputeGraspTorques(gains, kin, Eigen::VectorXd::Zero(18), ControlTarget{}, &out);
  EXPECT_LT(out.u_s.head(5).norm(), 1e-12);
  EXPECT_GT(out.u_s.tail(13).norm(), 0.1);
}

TEST(GraspController, AttitudeErrorIsTwiceSineTimesAxis) {
  const Eigen::Vector3d axis = Eigen::Vector3d(1, -2, 0.5).normalized();
  const double theta = 0.7;
  const Eigen::Matrix3d R = ExpSO3(Eigen::Vector3d(0.3, 0.1, -0.2));
  const Eigen::Matrix3d Rd = ExpSO3(theta * axis) * R;  // rotation taking R to R_d, world frame
  EXPECT_LT((AttitudeError(R, Rd) - 2 * std::sin(theta) * axis).norm(), 1e-12);
  EXPECT_LT(AttitudeError(R, R).norm(), 1e-15);
}

}  // namespace
}  // namespace vfg::control
