// The soft-fingertip law, and Bullet's contact geometry against the analytic face distance.

#include "sim/soft_contact.h"

#include <gtest/gtest.h>

#include "core/rotation.h"
#include "model/kinematics.h"
#include "sim/simulation.h"
#include "support/paper_fixture.h"

namespace vfg::sim {
namespace {

TEST(SoftContactLaw, QuadraticStiffnessAndAreaDamping) {
  ContactParams p;
  EXPECT_DOUBLE_EQ(ContactNormalForce(p, 0.07, 0.01, 0.0), 1e5 * 1e-4);  // 10 N at 10 mm
  EXPECT_DOUBLE_EQ(ContactNormalForce(p, 0.07, -0.001, 5.0), 0.0);       // no contact, no force
  EXPECT_NEAR(ContactDamping(p, 0.07, 0.01), M_PI * (2 * 0.07 * 0.01 - 1e-4), 1e-15);
  p.damping_law = ContactDampingLaw::kPrinted;
  EXPECT_NEAR(ContactDamping(p, 0.07, 0.01), M_PI * (0.07 * 0.07 - 1e-4), 1e-15);
  // The force never pulls: a fast separation clamps it at zero.
  EXPECT_DOUBLE_EQ(ContactNormalForce(p, 0.07, 0.001, -1e3), 0.0);
  EXPECT_NEAR(ContactElasticEnergy(p, 0.01), 1e5 * 1e-6 / 3, 1e-15);
  EXPECT_NEAR(ContactPatchRadius(0.07, 0.01), std::sqrt(0.0013), 1e-15);
}

// Places the prism so that fingertip `f` is pressed `depth` into the face with outward body
// normal n_O at offset Y (the face plane n . p = Y), then reads Bullet's contact.
ContactState PressInto(Simulation& sim, const model::HandArmModel& hand, int f, double depth,
                       const Eigen::Vector3d& n_O, double Y, const Eigen::Matrix3d& R) {
  model::KinematicsData kin(hand);
  const Eigen::VectorXd q = testing::Table3Q();
  model::ComputeKinematics(hand, q, &kin);
  const Eigen::Vector3d tip = kin.X_WT[f].translation();
  ObjectState o;
  o.X_WO.linear() = R;
  // (tip - x) . (R n) = Y + r - depth, with the tip over the face centre.
  o.X_WO.translation() = tip - (Y + hand.fingertips[f].radius - depth) * (R * n_O);
  sim.Reset(q, Eigen::VectorXd::Zero(18), o);
  return sim.QueryContacts()[f];
}

TEST(SoftContactLaw, FingertipPressedAKnownDepthGivesKDr2) {
  const model::HandArmModel hand = testing::PaperHand();
  const model::RigidObjectModel prism = testing::PaperPrism();
  Simulation sim(hand, prism, PhysicsConfig{});
  // Face 2 as the mesh defines it (the geometry Bullet collides with).
  const double s15 = std::sin(M_PI / 12), c15 = std::cos(M_PI / 12);
  const model::ObjectFace face = prism.faces[prism.NearestFace(Eigen::Vector3d(c15, 0, s15))];
  const Eigen::Vector3d n2 = face.normal;
  const Eigen::Matrix3d R = ExpSO3(Eigen::Vector3d(0.1, -0.2, 0.15));
  for (double depth : {0.001, 0.005, 0.010, 0.020}) {
    const ContactState c = PressInto(sim, hand, 1, depth, n2, face.offset, R);
    ASSERT_TRUE(c.in_contact);
    EXPECT_NEAR(c.dr, depth, 1e-9);
    EXPECT_NEAR(c.normal_force, 1e5 * depth * depth, 1e-9 * 1e5 * depth * depth + 1e-9);
    EXPECT_LT((c.normal_W - R * n2).norm(), 1e-9);
  }
}

TEST(SoftContactLaw, GapIsNegativeDeformationWithoutForce) {
  const model::HandArmModel hand = testing::PaperHand();
  Simulation sim(hand, testing::PaperPrism(), PhysicsConfig{});
  const ContactState c = PressInto(sim, hand, 0, -0.004, Eigen::Vector3d(0, 0, -1), 0.0927288793,
                                   Eigen::Matrix3d::Identity());
  EXPECT_FALSE(c.in_contact);
  EXPECT_NEAR(c.dr, -0.004, 1e-8);
  EXPECT_EQ(c.normal_force, 0.0);
}

}  // namespace
}  // namespace vfg::sim
