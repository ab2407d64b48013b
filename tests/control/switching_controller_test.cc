// Mode switching of the paper's scheme (eqs. 16-20) and of the baselines.

#include "control/switching_controller.h"

#include <gtest/gtest.h>

#include "control/controller_config.h"
#include "core/rotation.h"
#include "support/paper_fixture.h"

namespace vfg::control {
namespace {

class Switching : public ::testing::Test {
 protected:
  void SetUp() override {
    model::ComputeKinematics(hand, testing::Table3Q(), &kin);
    qd = Eigen::VectorXd::LinSpaced(18, -0.1, 0.2);
    measured.x = Eigen::Vector3d(0.15, 0.49, 0.69);
    measured.R = ExpSO3(Eigen::Vector3d(0.05, -0.1, 0.2));
  }
  SwitchingController Make(ControllerVariant v, VirtualGoalRule rule = VirtualGoalRule::kPaper) {
    SwitchingConfig c;
    c.variant = v;
    c.virtual_goal = rule;
    return SwitchingController(table2.Gains(hand), c, table2.x_d, table2.R_d);
  }
  model::HandArmModel hand = testing::PaperHand();
  model::KinematicsData kin{hand};
  ControllerConfig table2 = PaperTable2();
  Eigen::VectorXd qd;
  PoseMeasurement measured;
};

TEST_F(Switching, GraspOnlyUntilTheFirstMeasurement) {
  const SwitchingController c = Make(ControllerVariant::kPaper);
  SwitchingState state;
  ControlTorques u;
  SwitchingOutput out;
  c.Update(kin, qd, std::nullopt, &state, &u, &out);
  EXPECT_EQ(out.mode, ControlMode::kGraspOnly);
  EXPECT_LT(u.u_p.norm() + u.u_o.norm(), 1e-15);
  c.Update(kin, qd, measured, &state, &u, &out);
  EXPECT_EQ(out.mode, ControlMode::kObject);
  EXPECT_TRUE(out.switched);
  EXPECT_EQ(state.switches, 0);  // grasp-only -> object is not an object/virtual switch
}

TEST_F(Switching, LossLatchesEquations18And20AndKeepsUpContinuous) {
  const SwitchingController c = Make(ControllerVariant::kPaper);
  SwitchingState state;
  ControlTorques before, after;
  SwitchingOutput out;
  c.Update(kin, qd, measured, &state, &before, &out);
  c.Update(kin, qd, std::nullopt, &state, &after, &out);
  ASSERT_EQ(out.mode, ControlMode::kVirtualFrame);
  EXPECT_EQ(state.switches, 1);
  const Eigen::Vector3d x_c = FingertipCentroid(kin);
  EXPECT_LT((state.x_d_vir - (x_c + table2.x_d - measured.x)).norm(), 1e-15);
  const Eigen::Matrix3d R_vir = VirtualAttitudeFromPositions(kin);
  EXPECT_LT((state.R_d_vir - R_vir * measured.R.transpose() * table2.R_d).norm(), 1e-14);
  // u_p: x_d,vir - x_c = x_d - x, so it does not jump. u_s is unchanged.
  EXPECT_LT((after.u_p - before.u_p).norm(), 1e-12);
  EXPECT_LT((after.u_s - before.u_s).norm(), 1e-15);
  // u_o: eq. 20 keeps the body-frame error, i.e. e turns by R_vir R^T.
  const Eigen::Vector3d e_before = AttitudeError(measured.R, table2.R_d);
  const Eigen::Vector3d e_after = AttitudeError(R_vir, state.R_d_vir);
  EXPECT_LT((e_after - R_vir * measured.R.transpose() * e_before).norm(), 1e-12);
}

TEST_F(Switching, WorldErrorRuleMakesTheWholeTorqueContinuous) {
  const SwitchingController c = Make(ControllerVariant::kPaper, VirtualGoalRule::kWorldError);
  SwitchingState state;
  ControlTorques before, after;
  SwitchingOutput out;
  c.Update(kin, qd, measured, &state, &before, &out);
  c.Update(kin, qd, std::nullopt, &state, &after, &out);
  EXPECT_LT((after.u - before.u).norm(), 1e-12 * before.u.norm());
}

TEST_F(Switching, RecoveryReturnsToTheLiveMeasurement) {
  const SwitchingController c = Make(ControllerVariant::kPaper);
  SwitchingState state;
  ControlTorques u;
  SwitchingOutput out;
  c.Update(kin, qd, measured, &state, &u, &out);
  c.Update(kin, qd, std::nullopt, &state, &u, &out);
  PoseMeasurement live = measured;
  live.x += Eigen::Vector3d(0.01, 0, 0);
  c.Update(kin, qd, live, &state, &u, &out);
  EXPECT_EQ(out.mode, ControlMode::kObject);
  EXPECT_EQ(state.switches, 2);
  EXPECT_EQ(out.target.position, live.x);
  EXPECT_EQ(out.target.goal_position, table2.x_d);
}

TEST_F(Switching, BaselinesHoldTheLastPoseOrOnlyTheGrasp) {
  SwitchingState hold_state, grasp_state;
  ControlTorques u;
  SwitchingOutput out;
  const SwitchingController hold = Make(ControllerVariant::kHoldLast);
  hold.Update(kin, qd, measured, &hold_state, &u, &out);
  hold.Update(kin, qd, std::nullopt, &hold_state, &u, &out);
  EXPECT_EQ(out.mode, ControlMode::kStaleObject);
  EXPECT_EQ(out.target.position, measured.x);
  const SwitchingController grasp = Make(ControllerVariant::kGraspOnly);
  grasp.Update(kin, qd, measured, &grasp_state, &u, &out);
  grasp.Update(kin, qd, std::nullopt, &grasp_state, &u, &out);
  EXPECT_EQ(out.mode, ControlMode::kGraspOnly);
  EXPECT_LT(u.u_p.norm() + u.u_o.norm(), 1e-15);
}

}  // namespace
}  // namespace vfg::control
