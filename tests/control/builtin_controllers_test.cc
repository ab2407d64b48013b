// Mode switching of the paper's scheme (eqs. 16-20) and of the baselines, built through the
// registry; a controller of the test's own registered beside them.

#include "control/builtin_controllers.h"

#include <gtest/gtest.h>

#include "control/controller_config.h"
#include "control/controller_registry.h"
#include "core/rotation.h"
#include "support/paper_fixture.h"

namespace vfg::control {
namespace {

class Switching : public ::testing::Test {
 protected:
  void SetUp() override {
    model::ComputeKinematics(hand, q, &kin);
    qd = Eigen::VectorXd::LinSpaced(18, -0.1, 0.2);
    measured.x = Eigen::Vector3d(0.15, 0.49, 0.69);
    measured.R = ExpSO3(Eigen::Vector3d(0.05, -0.1, 0.2));
  }
  std::unique_ptr<Controller> Make(const char* name,
                                   VirtualGoalRule rule = VirtualGoalRule::kPaper) const {
    ControllerConfig c = table2;
    c.virtual_goal = rule;
    return MakeController(name, c.Context(hand));
  }
  // One update: the torques into *u, the output into *out.
  void Update(const Controller& c, const std::optional<PoseMeasurement>& m, ControllerState* state,
              ControlTorques* u, ControlOutput* out) const {
    *out = c.Compute({0.0, q, kin, qd, m}, state);
    *u = out->torques;
  }
  model::HandArmModel hand = testing::PaperHand();
  Eigen::VectorXd q = testing::Table3Q();
  model::KinematicsData kin{hand};
  ControllerConfig table2 = PaperTable2();
  Eigen::VectorXd qd;
  PoseMeasurement measured;
};

TEST_F(Switching, GraspOnlyUntilTheFirstMeasurement) {
  const auto c = Make("paper");
  ControllerState state;
  ControlTorques u;
  ControlOutput out;
  Update(*c, std::nullopt, &state, &u, &out);
  EXPECT_EQ(out.mode, ControlMode::kGraspOnly);
  EXPECT_LT(u.u_p.norm() + u.u_o.norm(), 1e-15);
  Update(*c, measured, &state, &u, &out);
  EXPECT_EQ(out.mode, ControlMode::kObject);
  EXPECT_TRUE(out.switched);
  EXPECT_EQ(state.switches, 0);  // grasp-only -> object is not an object/virtual switch
}

TEST_F(Switching, LossLatchesEquations18And20AndKeepsUpContinuous) {
  const auto c = Make("paper");
  ControllerState state;
  ControlTorques before, after;
  ControlOutput out;
  Update(*c, measured, &state, &before, &out);
  Update(*c, std::nullopt, &state, &after, &out);
  ASSERT_EQ(out.mode, ControlMode::kVirtualFrame);
  EXPECT_EQ(state.switches, 1);
  const Eigen::Vector3d x_c = FingertipCentroid(kin);
  EXPECT_LT((state.x_d_vir - (x_c + table2.x_d - measured.x)).norm(), 1e-15);
  const Eigen::Matrix3d R_vir = VirtualAttitudeFromPositions(kin);
  EXPECT_LT((state.R_d_vir - R_vir * measured.R.transpose() * table2.R_d.rotation).norm(), 1e-14);
  // u_p: x_d,vir - x_c = x_d - x, so it does not jump. u_s is unchanged.
  EXPECT_LT((after.u_p - before.u_p).norm(), 1e-12);
  EXPECT_LT((after.u_s - before.u_s).norm(), 1e-15);
  // u_o: eq. 20 keeps the body-frame error, i.e. e turns by R_vir R^T.
  const Eigen::Vector3d e_before = AttitudeError(measured.R, table2.R_d.rotation);
  const Eigen::Vector3d e_after = AttitudeError(R_vir, state.R_d_vir);
  EXPECT_LT((e_after - R_vir * measured.R.transpose() * e_before).norm(), 1e-12);
}

TEST_F(Switching, WorldErrorRuleMakesTheWholeTorqueContinuous) {
  const auto c = Make("paper", VirtualGoalRule::kWorldError);
  ControllerState state;
  ControlTorques before, after;
  ControlOutput out;
  Update(*c, measured, &state, &before, &out);
  Update(*c, std::nullopt, &state, &after, &out);
  EXPECT_LT((after.u - before.u).norm(), 1e-12 * before.u.norm());
}

TEST_F(Switching, RecoveryReturnsToTheLiveMeasurement) {
  const auto c = Make("paper");
  ControllerState state;
  ControlTorques u;
  ControlOutput out;
  Update(*c, measured, &state, &u, &out);
  Update(*c, std::nullopt, &state, &u, &out);
  PoseMeasurement live = measured;
  live.x += Eigen::Vector3d(0.01, 0, 0);
  Update(*c, live, &state, &u, &out);
  EXPECT_EQ(out.mode, ControlMode::kObject);
  EXPECT_EQ(state.switches, 2);
  EXPECT_EQ(out.target.position, live.x);
  EXPECT_EQ(out.target.goal_position, table2.x_d);
}

TEST_F(Switching, BaselinesHoldTheLastPoseOrOnlyTheGrasp) {
  ControllerState hold_state, grasp_state;
  ControlTorques u;
  ControlOutput out;
  const auto hold = Make("hold_last");
  Update(*hold, measured, &hold_state, &u, &out);
  Update(*hold, std::nullopt, &hold_state, &u, &out);
  EXPECT_EQ(out.mode, ControlMode::kStaleObject);
  EXPECT_EQ(out.target.position, measured.x);
  const auto grasp = Make("grasp_only");
  Update(*grasp, measured, &grasp_state, &u, &out);
  Update(*grasp, std::nullopt, &grasp_state, &u, &out);
  EXPECT_EQ(out.mode, ControlMode::kGraspOnly);
  EXPECT_LT(u.u_p.norm() + u.u_o.norm(), 1e-15);
}

}  // namespace
}  // namespace vfg::control
