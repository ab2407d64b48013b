// A non-convex object behaves as one: an L-bracket standing as a tent, its inner corner over
// four fixed soft supports, stays put on its convex pieces and is thrown off by its hull.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "l_bracket.h"
#include "model/hand_arm_model.h"
#include "sim/simulation.h"
#include "support/temp_dirs.h"

namespace vfg::sim {
namespace {

constexpr double kTipRadius = 0.008;  // [m]

// A "hand" of fixed soft spheres: each on a revolute joint about z through its centre, so
// neither gravity nor a contact force (through the centre) can move the centre.
model::HandArmModel Supports(const std::vector<Eigen::Vector3d>& centres) {
  model::HandArmModel h;
  h.name = "supports";
  for (std::size_t i = 0; i < centres.size(); ++i) {
    model::Joint j;
    j.name = "support_" + std::to_string(i);
    j.X_PJ.translation() = centres[i];
    model::Body b;
    b.name = j.name;
    b.mass = 0.05;
    b.inertia_diag = Eigen::Vector3d::Constant(1e-5);
    model::Fingertip tip;
    tip.link_name = j.name;
    tip.body = static_cast<int>(i);
    tip.radius = kTipRadius;
    tip.chain = {static_cast<int>(i)};
    h.joints.push_back(j);
    h.bodies.push_back(b);
    h.fingertips.push_back(tip);
  }
  return h;
}

// Sphere centres touching the bracket's two inner faces (the tent's underside), 15 mm down
// each face from the inner corner, at y = +-12 mm; the bracket's COM at the origin.
std::vector<Eigen::Vector3d> InnerFaceSupports(const model::RigidObjectModel& bracket) {
  // The inner corner: the highest vertex on x = 0 below the outer corner (the mesh's top).
  double inner_z = -1, top = -1;
  for (const Eigen::Vector3d& v : bracket.mesh.vertices) top = std::max(top, v.z());
  for (const Eigen::Vector3d& v : bracket.mesh.vertices)
    if (std::abs(v.x()) < 1e-9 && v.z() < top - 1e-6) inner_z = std::max(inner_z, v.z());
  std::vector<Eigen::Vector3d> centres;
  for (double side : {-1.0, 1.0}) {
    const Eigen::Vector3d down_face(side * M_SQRT1_2, 0, -M_SQRT1_2);  // along the inner face
    const Eigen::Vector3d normal(-side * M_SQRT1_2, 0, -M_SQRT1_2);    // out of the face
    for (double y : {-0.012, 0.012})
      centres.push_back(Eigen::Vector3d(0, y, inner_z) + 0.015 * down_face + kTipRadius * normal);
  }
  return centres;
}

struct Motion {
  double translation_m = 0, rotation_deg = 0, sink_m = 0, speed_m_s = 0;
  int pieces = 0;
};

// 0.5 s under gravity from rest; how far the bracket moved and turned.
Motion Settle(const model::RigidObjectModel& bracket, const model::HandArmModel& supports) {
  PhysicsConfig config;
  config.gravity = Eigen::Vector3d(0, 0, -9.81);
  // Less friction than the 45-degree faces would need to hold the bracket by friction alone:
  // it rests on the normal forces (a hull jammed onto the supports would be held by friction).
  config.contact.friction_mu = 0.5;
  Simulation sim(supports, bracket, config);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(supports.num_dofs());
  sim.Reset(zero, zero, ObjectState{});
  for (int i = 0; i < 2000; ++i) sim.Step();
  Motion m;
  m.translation_m = sim.object().X_WO.translation().norm();
  m.sink_m = -sim.object().X_WO.translation().z();
  m.speed_m_s = sim.object().v_WO.norm();
  m.rotation_deg = Eigen::AngleAxisd(sim.object().X_WO.linear()).angle() * 180 / M_PI;
  m.pieces = static_cast<int>(sim.object_collision().pieces.size());
  return m;
}

TEST(NonConvexObject, LBracketOnItsInnerCornerStaysWhereItsHullWouldNot) {
  const std::filesystem::path cache =
      testing::TempPath("vfg_hacd_cache_" + std::to_string(::getpid()));
  ASSERT_EQ(::setenv("XDG_CACHE_HOME", cache.c_str(), 1), 0);
  const model::RigidObjectModel bracket = testing::LBracketObject();
  const model::HandArmModel supports = Supports(InnerFaceSupports(bracket));
  const Motion pieces = Settle(bracket, supports);
  // The same bracket collided as its convex hull.
  const Motion whole = Settle(testing::LBracketObject(/*hull=*/true), supports);
  ::unsetenv("XDG_CACHE_HOME");
  std::printf(
      "decomposed (%d pieces): moved %.4f m, turned %.3f deg; hull (%d piece): moved "
      "%.4f m, turned %.3f deg\n",
      pieces.pieces, pieces.translation_m, pieces.rotation_deg, whole.pieces, whole.translation_m,
      whole.rotation_deg);
  EXPECT_GE(pieces.pieces, 2);
  EXPECT_EQ(whole.pieces, 1);
  // It sinks by the soft tips' deformation only: each of the 4 tips carries m g / (4 cos 45)
  // along its 45-degree normal, k dr^2 = f, and the bracket drops by dr / cos 45.
  const double f = bracket.mass * 9.81 / (4 * M_SQRT1_2);
  const double sink = std::sqrt(f / PhysicsConfig{}.contact.stiffness_k) / M_SQRT1_2;
  std::printf("sink %.5f m (closed form %.5f m), speed %.2g m/s\n", pieces.sink_m, sink,
              pieces.speed_m_s);
  EXPECT_NEAR(pieces.sink_m, sink, 0.05 * sink);
  EXPECT_NEAR(pieces.translation_m, pieces.sink_m, 1e-6);
  EXPECT_LT(pieces.rotation_deg, 0.1);
  EXPECT_GT(whole.translation_m, 0.02);  // the supports lie inside the hull: thrown off
  // The decomposition was stored in the test's cache folder, nowhere else.
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(cache / "vfgrasp"),
                          std::filesystem::directory_iterator()),
            1);
}

}  // namespace
}  // namespace vfg::sim
