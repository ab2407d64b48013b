// Dynamics checks of the Bullet world: free fall, no-slip rolling, determinism, bad input.

#include "sim/simulation.h"

#include <gtest/gtest.h>

#include "control/controller_config.h"
#include "control/grasp_controller.h"
#include "core/error.h"
#include "model/kinematics.h"
#include "support/paper_fixture.h"

namespace vfg::sim {
namespace {

TEST(Simulation, FreeObjectFallsWithGravityAndSpinsFreely) {
  PhysicsConfig config;
  config.gravity = Eigen::Vector3d(0, 0, -9.81);
  Simulation sim(testing::PaperHand(), testing::PaperPrism(), config);
  ObjectState o;
  o.X_WO.translation() = Eigen::Vector3d(5, 5, 5);  // far from the hand
  o.w_WO = Eigen::Vector3d(0, 3.0, 0);              // about the principal axis y: stays constant
  sim.Reset(testing::Table3Q(), Eigen::VectorXd::Zero(18), o);
  const int steps = 4000;  // 1 s
  for (int i = 0; i < steps; ++i) sim.Step();
  EXPECT_EQ(sim.time_us(), 1000000);
  // Semi-implicit Euler: v_k = -g k dt, z_N = z_0 - g dt^2 N (N + 1) / 2.
  const double dt = config.dt_s, N = steps;
  EXPECT_NEAR(sim.object().X_WO.translation().z(), 5.0 - 9.81 * dt * dt * N * (N + 1) / 2, 1e-9);
  EXPECT_NEAR(sim.object().v_WO.z(), -9.81 * N * dt, 1e-9);
  EXPECT_LT((sim.object().w_WO - Eigen::Vector3d(0, 3.0, 0)).norm(), 1e-9);
}

class GraspedPrism : public ::testing::Test {
 protected:
  void SetUp() override {
    ObjectState o;
    o.X_WO.translation() = testing::Table3X();
    sim.Reset(testing::Table3Q(), Eigen::VectorXd::Zero(18), o);
    controller = control::PaperTable2();
    controller.finger_damping_scale = 10;
    gains = controller.Gains(hand);
    target.goal_position = controller.x_d;
    target.goal_attitude = controller.R_d.rotation;
  }
  // One control period (4 physics steps) of the paper's controller with the true pose.
  void ControlStep() {
    model::ComputeKinematics(hand, sim.q(), &kin);
    target.position = sim.object().X_WO.translation();
    target.attitude = sim.object().X_WO.linear();
    control::ComputeGraspTorques(gains, kin, sim.qd(), target, &torques);
    sim.SetJointTorques(torques.u);
    for (int i = 0; i < 4; ++i) sim.Step();
  }
  model::HandArmModel hand = testing::PaperHand();
  Simulation sim{hand, testing::PaperPrism(), PhysicsConfig{}};
  control::ControllerConfig controller;
  control::GraspGains gains;
  control::ControlTarget target;
  control::ControlTorques torques;
  model::KinematicsData kin{hand};
};

TEST_F(GraspedPrism, ContactPointsRollWithoutSlipping) {
  // The material points of tip and object at the contact centre share their tangential velocity.
  double worst_slip = 0, typical_speed = 0;
  for (int k = 0; k < 500; ++k) {
    ControlStep();
    model::ComputeKinematics(hand, sim.q(), &kin);
    const auto contacts = sim.QueryContacts();
    for (int f = 0; f < 3; ++f) {
      const ContactState& c = contacts[f];
      ASSERT_TRUE(c.in_contact);
      const Eigen::Vector3d x_tip = kin.X_WT[f].translation();
      const Eigen::Vector3d w_tip = kin.J_omega[f] * sim.qd();
      const Eigen::Vector3d v_tip = kin.J_tip[f] * sim.qd() + w_tip.cross(c.point_W - x_tip);
      const ObjectState& o = sim.object();
      const Eigen::Vector3d v_obj = o.v_WO + o.w_WO.cross(c.point_W - o.X_WO.translation());
      const Eigen::Vector3d rel = v_tip - v_obj;
      const Eigen::Vector3d tangential = rel - rel.dot(c.normal_W) * c.normal_W;
      worst_slip = std::max(worst_slip, tangential.norm());
      typical_speed = std::max(typical_speed, v_obj.norm());
    }
  }
  EXPECT_GT(typical_speed, 0.01);  // the object really moves
  EXPECT_LT(worst_slip, 1e-3 * typical_speed);
  EXPECT_EQ(sim.slip_steps(), 0);
}

TEST_F(GraspedPrism, RunsAreBitIdentical) {
  for (int k = 0; k < 200; ++k) ControlStep();
  const Eigen::VectorXd q1 = sim.q();
  const Eigen::Vector3d x1 = sim.object().X_WO.translation();
  SetUp();
  for (int k = 0; k < 200; ++k) ControlStep();
  EXPECT_EQ(sim.q(), q1);
  EXPECT_EQ(sim.object().X_WO.translation(), x1);
}

TEST(Simulation, RejectsWrongSizes) {
  Simulation sim(testing::PaperHand(), testing::PaperPrism(), PhysicsConfig{});
  EXPECT_THROW(sim.Reset(Eigen::VectorXd::Zero(3), Eigen::VectorXd::Zero(3), ObjectState{}),
               vfg::Error);
  EXPECT_THROW(sim.SetJointTorques(Eigen::VectorXd::Zero(17)), vfg::Error);
}

}  // namespace
}  // namespace vfg::sim
