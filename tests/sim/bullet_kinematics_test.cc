// Our forward kinematics against Bullet's own link transforms (the URDF -> btMultiBody mapping).

#include <gtest/gtest.h>

#include <random>

#include "model/kinematics.h"
#include "sim/simulation.h"
#include "support/paper_fixture.h"

namespace vfg::sim {
namespace {

TEST(BulletKinematics, OwnFkMatchesBulletLinkTransformsForRandomPostures) {
  const model::HandArmModel hand = testing::PaperHand();
  Simulation sim(hand, testing::PaperPrism(), PhysicsConfig{});
  model::KinematicsData kin(hand);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  double worst_position = 0, worst_rotation = 0;
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::VectorXd q(18);
    for (int i = 0; i < 18; ++i) q[i] = angle(rng);
    ObjectState far;
    far.X_WO.translation() = Eigen::Vector3d(10, 10, 10);
    sim.Reset(q, Eigen::VectorXd::Zero(18), far);
    model::ComputeKinematics(hand, q, &kin);
    for (int b = 0; b < 18; ++b) {
      const Eigen::Isometry3d X = sim.BulletBodyPose(b);
      worst_position =
          std::max(worst_position, (X.translation() - kin.X_WB[b].translation()).norm());
      worst_rotation = std::max(worst_rotation, (X.linear() - kin.X_WB[b].linear()).norm());
    }
    for (int f = 0; f < 3; ++f)
      worst_position = std::max(worst_position,
                                (sim.BulletFingertipCentre(f) - kin.X_WT[f].translation()).norm());
  }
  EXPECT_LT(worst_position, 1e-9);
  EXPECT_LT(worst_rotation, 1e-9);
}

}  // namespace
}  // namespace vfg::sim
