// Our forward kinematics and fingertip Jacobians against finite differences of the same FK.

#include "model/kinematics.h"

#include <gtest/gtest.h>

#include <random>

#include "core/rotation.h"
#include "support/paper_fixture.h"

namespace vfg::model {
namespace {

class KinematicsTest : public ::testing::Test {
 protected:
  HandArmModel hand = testing::PaperHand();
};

TEST_F(KinematicsTest, TipJacobiansMatchCentralDifferences) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  KinematicsData kin(hand), plus(hand), minus(hand);
  const double h = 1e-6;
  for (int trial = 0; trial < 10; ++trial) {
    Eigen::VectorXd q(18);
    for (int i = 0; i < 18; ++i) q[i] = angle(rng);
    ComputeKinematics(hand, q, &kin);
    for (int k = 0; k < 18; ++k) {
      Eigen::VectorXd qp = q, qm = q;
      qp[k] += h;
      qm[k] -= h;
      ComputeKinematics(hand, qp, &plus);
      ComputeKinematics(hand, qm, &minus);
      for (std::size_t f = 0; f < hand.fingertips.size(); ++f) {
        const Eigen::Vector3d dx =
            (plus.X_WT[f].translation() - minus.X_WT[f].translation()) / (2 * h);
        const Eigen::Vector3d dw =
            LogSO3(plus.X_WT[f].linear() * minus.X_WT[f].linear().transpose()) / (2 * h);
        EXPECT_LT((kin.J_tip[f].col(k) - dx).norm(), 1e-6) << "tip " << f << " joint " << k;
        EXPECT_LT((kin.J_omega[f].col(k) - dw).norm(), 1e-6) << "tip " << f << " joint " << k;
      }
    }
  }
}

TEST_F(KinematicsTest, TipJacobiansOnlyUseTheFingersOwnChain) {
  KinematicsData kin(hand);
  ComputeKinematics(hand, testing::Table3Q(), &kin);
  // Finger i's tip is moved by the arm (0..4) and its own joints only.
  const int own_begin[3] = {5, 10, 14}, own_end[3] = {10, 14, 18};
  for (int f = 0; f < 3; ++f)
    for (int k = 0; k < 18; ++k) {
      const bool moves = k < 5 || (k >= own_begin[f] && k < own_end[f]);
      EXPECT_EQ(kin.J_omega[f].col(k).norm() > 0.5, moves) << "tip " << f << " joint " << k;
    }
}

TEST_F(KinematicsTest, Table3PostureTouchesThePrismFacesWithLayoutR2) {
  // Tip centres of layout R2 at t = 0 (src/model/README.md, "The hand-arm"; 4 decimals).
  KinematicsData kin(hand);
  ComputeKinematics(hand, testing::Table3Q(), &kin);
  EXPECT_LT((kin.X_WT[0].translation() - Eigen::Vector3d(0.1580, 0.5010, 0.5248)).norm(), 2e-4);
  EXPECT_LT((kin.X_WT[1].translation() - Eigen::Vector3d(0.2657, 0.5010, 0.7099)).norm(), 2e-4);
  EXPECT_LT((kin.X_WT[2].translation() - Eigen::Vector3d(0.0503, 0.5010, 0.7099)).norm(), 2e-4);
}

TEST_F(KinematicsTest, KineticEnergyOfASingleJointMotion) {
  // Only the last distal joint moves: E = 1/2 I_joint qd^2 with I about the joint axis.
  KinematicsData kin(hand);
  const Eigen::VectorXd q = testing::Table3Q();
  ComputeKinematics(hand, q, &kin);
  Eigen::VectorXd qd = Eigen::VectorXd::Zero(18);
  qd[17] = 2.0;
  const Body& b = hand.bodies[17];
  // Axis is x of the body frame; parallel-axis term with the CoM 0.07 m along z.
  const double I_axis = b.inertia_diag.x() + b.mass * b.com_B.squaredNorm();
  EXPECT_NEAR(KineticEnergy(hand, kin, qd), 0.5 * I_axis * 4.0, 1e-12);
}

}  // namespace
}  // namespace vfg::model
