#include "model/hand_arm_model.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "support/paper_fixture.h"

namespace vfg::model {
namespace {

TEST(HandArmModel, LoadsTheJointOrderTable1MassesAndFingertips) {
  const HandArmModel hand = testing::PaperHand();
  ASSERT_EQ(hand.num_dofs(), 18);
  for (int i = 0; i < 18; ++i) EXPECT_EQ(hand.joints[i].name, testing::JointOrder()[i]);
  // Table 1 masses: arm links on a2, a3, a5; finger links 0.25, 0.15, 0.10 kg.
  EXPECT_DOUBLE_EQ(hand.bodies[1].mass, 1.3);
  EXPECT_DOUBLE_EQ(hand.bodies[2].mass, 1.0);
  EXPECT_DOUBLE_EQ(hand.bodies[4].mass, 0.4);
  EXPECT_DOUBLE_EQ(hand.bodies[0].mass, 0.0);  // massless frame between co-located a1, a2
  for (int first : {7, 11, 15}) {
    EXPECT_DOUBLE_EQ(hand.bodies[first].mass, 0.25);
    EXPECT_DOUBLE_EQ(hand.bodies[first + 1].mass, 0.15);
    EXPECT_DOUBLE_EQ(hand.bodies[first + 2].mass, 0.10);
  }
  // Table 1 inertia about the proximal joint = CoM inertia + m l_g^2 on the transverse axes.
  const Body& a1 = hand.bodies[1];
  EXPECT_NEAR(a1.inertia_diag.x() + a1.mass * a1.com_B.squaredNorm(), 0.7453, 1e-4);
  ASSERT_EQ(hand.fingertips.size(), 3u);
  const int tip_bodies[3] = {9, 13, 17};
  for (int f = 0; f < 3; ++f) {
    EXPECT_DOUBLE_EQ(hand.fingertips[f].radius, 0.07);
    EXPECT_EQ(hand.fingertips[f].body, tip_bodies[f]);
    EXPECT_NEAR(hand.fingertips[f].X_BT.translation().z(), 0.14, 1e-12);
    EXPECT_EQ(hand.fingertips[f].chain.size(), f == 0 ? 10u : 9u);
  }
}

TEST(HandArmModel, RejectsAnIncompleteOrMisorderedJointList) {
  std::vector<std::string> order = testing::JointOrder();
  order.pop_back();
  EXPECT_THROW(LoadHandArmUrdf(testing::Asset("hand_arm.urdf"), order, {"thumb_tip"}), vfg::Error);
  order = testing::JointOrder();
  std::swap(order[5], order[6]);  // j12 before its parent j11
  EXPECT_THROW(LoadHandArmUrdf(testing::Asset("hand_arm.urdf"), order, {"thumb_tip"}), vfg::Error);
}

TEST(HandArmModel, MissingFileAndUnknownFingertipAreClearErrors) {
  try {
    LoadHandArmUrdf("/nonexistent/robot.urdf", testing::JointOrder(), {});
    FAIL();
  } catch (const vfg::Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/robot.urdf"), std::string::npos);
  }
  // A fingertip list that leaves a collision sphere unaccounted for is rejected.
  EXPECT_THROW(LoadHandArmUrdf(testing::Asset("hand_arm.urdf"), testing::JointOrder(),
                               {"thumb_tip", "finger2_tip"}),
               vfg::Error);
  EXPECT_THROW(LoadHandArmUrdf(testing::Asset("hand_arm.urdf"), testing::JointOrder(),
                               {"thumb_tip", "finger2_tip", "no_such_tip"}),
               vfg::Error);
}

TEST(HandArmModel, RejectsOffDiagonalInertia) {
  const auto dir = testing::FreshDir("urdf_inertia");
  const auto file = testing::WriteFile(dir / "r.urdf", R"(<robot name="r">
  <link name="base"/>
  <joint name="j" type="revolute"><parent link="base"/><child link="l"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <link name="l"><inertial><mass value="1"/>
    <inertia ixx="1" ixy="0.1" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
</robot>)");
  EXPECT_THROW(LoadHandArmUrdf(file, {"j"}, {}), vfg::Error);
}

}  // namespace
}  // namespace vfg::model
