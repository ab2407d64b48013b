// Dynamics checks of the Bullet world: free fall, no-slip rolling, determinism, bad input.

#include "sim/simulation.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "control/controller_config.h"
#include "control/grasp_controller.h"
#include "core/error.h"
#include "model/kinematics.h"
#include "support/moved_object.h"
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

// The box and an off-centre, turned copy of it (its mesh frame F away from the COM and not
// principal), from the same place and motion: tumbling free under gravity, and pressed 5 mm into
// the thumb's tip (free joints, no torques). The world positions of the copy's file vertices
// follow the box's own, so neither the dynamics nor the contact sees where the file put its
// origin and axes.
TEST(Simulation, AnOffCentreMeshMovesAsTheCentredOne) {
  const auto dir = testing::FreshDir("sim_off_com");
  const model::HandArmModel hand = testing::PaperHand();
  const model::RigidObjectModel box = model::LoadObjectUrdf(testing::Asset("objects/box/box.urdf"));
  const Eigen::Isometry3d X_FB = testing::OffCentrePose();
  const model::RigidObjectModel copy =
      model::LoadObjectUrdf(testing::WriteMovedBox(dir, X_FB, testing::CopyInertial::kFullTensor));
  model::KinematicsData kin(hand);
  model::ComputeKinematics(hand, testing::Table3Q(), &kin);
  const Eigen::Vector3d thumb = kin.X_WT[0].translation();
  const model::TriangleMesh file =
      testing::BoxMesh();  // its vertices p_B; the copy's p_F = X_FB p_B
  for (const bool pressed : {false, true}) {
    PhysicsConfig config;
    if (!pressed) config.gravity = Eigen::Vector3d(0, 0, -9.81);
    Simulation sim_box(hand, box, config), sim_copy(hand, copy, config);
    ObjectState o;
    // Far from the hand, or with the bottom face (z = -15 mm) 65 mm above the tip's centre.
    o.X_WO.translation() = pressed ? Eigen::Vector3d(thumb + Eigen::Vector3d(0.005, -0.003, 0.08))
                                   : Eigen::Vector3d(5, 5, 5);
    if (!pressed) o.X_WO.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()).matrix();
    o.v_WO = Eigen::Vector3d(0.1, -0.2, 0.3);
    o.w_WO = Eigen::Vector3d(4.0, 1.0, -6.0) * (pressed ? 0.1 : 1.0);  // about no principal axis
    // The copy's mesh frame where the box's solid is (X_WF = X_WB X_FB^-1), its body frame there.
    ObjectState c = o;
    c.X_WO = o.X_WO * X_FB.inverse() * copy.X_OF.inverse();
    sim_box.Reset(testing::Table3Q(), Eigen::VectorXd::Zero(18), o);
    sim_copy.Reset(testing::Table3Q(), Eigen::VectorXd::Zero(18), c);
    double worst = 0.0, thumb_force = 0.0;
    for (int step = 1; step <= 2000; ++step) {  // 0.5 s
      sim_box.Step();
      sim_copy.Step();
      if (step == 1) thumb_force = sim_box.contacts()[0].normal_force;
      if (step % 100) continue;
      for (const Eigen::Vector3d& p_B : file.vertices) {
        const Eigen::Vector3d box_W = sim_box.object().X_WO * p_B;
        const Eigen::Vector3d copy_W = sim_copy.object().X_WO * copy.X_OF * (X_FB * p_B);
        worst = std::max(worst, (box_W - copy_W).norm());
      }
    }
    EXPECT_LT(worst, 1e-9) << (pressed ? "pressed" : "free");
    if (pressed) {
      EXPECT_NEAR(thumb_force, 1e5 * 0.005 * 0.005, 1.0);  // k dr^2 at about 5 mm
    } else {
      EXPECT_GT((sim_box.object().w_WO - o.w_WO).norm(), 0.1);  // it tumbled: w turned
    }
  }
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
