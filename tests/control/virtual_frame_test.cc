#include "control/virtual_frame.h"

#include <gtest/gtest.h>

#include "core/rotation.h"
#include "support/paper_fixture.h"

namespace vfg::control {
namespace {

TEST(VirtualFrame, OptionAIsARotationAndMatchesThePrismAtTable3) {
  const model::HandArmModel hand = testing::PaperHand();
  model::KinematicsData kin(hand);
  model::ComputeKinematics(hand, testing::Table3Q(), &kin);
  const Eigen::Matrix3d R = VirtualAttitudeFromPositions(kin);
  EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
  // Layout R2 puts the three tips in the prism's mid-plane, symmetric: R_vir(0) = R(0) = I.
  EXPECT_LT(Degrees(RotationDistance(R, Eigen::Matrix3d::Identity())), 0.1);
}

TEST(VirtualFrame, OptionBTurnsWithTheFingertipsAndStartsAsOptionA) {
  const model::HandArmModel hand = testing::PaperHand();
  model::KinematicsData kin(hand);
  model::ComputeKinematics(hand, testing::Table3Q(), &kin);
  const VirtualFrameAnchor anchor = AnchorVirtualFrame(kin);
  EXPECT_LT(
      (VirtualAttitude(VirtualFrameKind::kFingertipAttitudes, kin, anchor) - anchor.R_vir).norm(),
      1e-12);
  // Turn every fingertip frame by the same Q: the virtual frame turns by Q.
  const Eigen::Matrix3d Q = ExpSO3(Eigen::Vector3d(0.2, -0.4, 0.1));
  for (auto& X : kin.X_WT) X.linear() = Q * X.linear();
  const Eigen::Matrix3d R_B = VirtualAttitude(VirtualFrameKind::kFingertipAttitudes, kin, anchor);
  EXPECT_LT((R_B - Q * anchor.R_vir).norm(), 1e-12);
  // Option A ignores attitudes: unchanged.
  EXPECT_LT(
      (VirtualAttitude(VirtualFrameKind::kFingertipPositions, kin, anchor) - anchor.R_vir).norm(),
      1e-12);
}

}  // namespace
}  // namespace vfg::control
