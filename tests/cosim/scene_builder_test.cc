// The camera's view of the simulated scene: instance ids where the geometry says, tag
// visibility from the rendered mask.

#include "cosim/scene_builder.h"

#include <gtest/gtest.h>

#include "camera/render/renderer.h"
#include "camera/tag_visibility.h"
#include "cosim/scenario.h"
#include "support/paper_fixture.h"

namespace vfg::cosim {
namespace {

class PaperView : public ::testing::Test {
 protected:
  void SetUp() override {
    model::ComputeKinematics(hand, testing::Table3Q(), &kin);
    X_WO.translation() = testing::Table3X();
    X_WC = scenario.cameras.front().camera.mount.pose;
  }
  Eigen::Vector2d Project(const Eigen::Vector3d& p_W) const {
    const Eigen::Vector3d p = X_WC.inverse() * p_W;
    const cam::Intrinsics& k = scenario.cameras.front().camera.intrinsics;
    return Eigen::Vector2d(k.fx * p.x() / p.z() + k.cx, k.fy * p.y() / p.z() + k.cy);
  }
  Scenario scenario =
      LoadScenario(testing::SourceRoot() / "experiments" / "paper_ground_truth.yaml");
  model::HandArmModel hand = testing::PaperHand();
  model::RigidObjectModel prism = testing::PaperPrism();
  model::KinematicsData kin{hand};
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_WC;
  cam::Renderer renderer{scenario.cameras.front().camera};
};

TEST_F(PaperView, BodiesGetTheirFingersInstanceIds) {
  const SceneBuilder b(hand, prism, scenario.cameras.front().tags, scenario.look);
  for (int body : {0, 1, 2, 3, 4}) EXPECT_EQ(b.BodyInstance(body), instance::kArm);
  for (int body = 5; body < 10; ++body) EXPECT_EQ(b.BodyInstance(body), instance::kFingerBase);
  for (int body = 10; body < 14; ++body) EXPECT_EQ(b.BodyInstance(body), instance::kFingerBase + 1);
  for (int body = 14; body < 18; ++body) EXPECT_EQ(b.BodyInstance(body), instance::kFingerBase + 2);
}

TEST_F(PaperView, FingertipsAppearWhereTheyAreWithTheirDepth) {
  const SceneBuilder b(hand, prism, scenario.cameras.front().tags, scenario.look);
  cam::Scene scene;
  b.Build(kin, X_WO, {}, &scene);
  const cam::RenderedFrame f = renderer.Render(scene, X_WC, cam::RenderOutputs::kRgbDepthMask);
  int seen = 0;
  for (int tip = 0; tip < 3; ++tip) {
    const Eigen::Vector3d c_W = kin.X_WT[tip].translation();
    const Eigen::Vector2d px = Project(c_W);
    const int u = static_cast<int>(std::lround(px.x())), v = static_cast<int>(std::lround(px.y()));
    ASSERT_TRUE(u >= 0 && v >= 0 && u < 640 && v < 480);
    const std::uint16_t id = f.mask.at<std::uint16_t>(v, u);
    const double z = (X_WC.inverse() * c_W).z();
    if (id == instance::kFingerBase + tip) {
      // The front of the sphere along that ray: between z - r and z.
      EXPECT_GT(f.depth.at<float>(v, u), z - 0.07 - 1e-3);
      EXPECT_LT(f.depth.at<float>(v, u), z);
      ++seen;
    } else {
      EXPECT_LT(f.depth.at<float>(v, u), z - 0.07);  // something nearer hides it
    }
  }
  EXPECT_GE(seen, 2);  // the default camera sees the thumb and finger 2 at the start pose
}

TEST_F(PaperView, OccluderOverATagHalvesItsVisibleFraction) {
  const SceneBuilder b(hand, prism, scenario.cameras.front().tags, scenario.look);
  cam::Scene scene;
  b.Build(kin, X_WO, {}, &scene);
  const cam::RenderedFrame clear = renderer.Render(scene, X_WC, cam::RenderOutputs::kRgbDepthMask);
  const Eigen::Isometry3d X_CO = X_WC.inverse() * X_WO;
  const auto before =
      cam::ComputeTagVisibility(scenario.cameras.front().camera, scenario.cameras.front().tags,
                                X_CO, clear.mask, instance::kObject);
  // The end-cap tag (id 6) is fully visible from the default camera at the start pose.
  const auto tag6 =
      std::find_if(before.begin(), before.end(), [](const auto& v) { return v.id == 6; });
  ASSERT_NE(tag6, before.end());
  ASSERT_TRUE(tag6->faces_camera);
  EXPECT_GT(tag6->visible_fraction, 0.97);
  EXPECT_NEAR(tag6->in_frame_fraction, 1.0, 1e-9);
  EXPECT_GT(tag6->area_px, 500);
  // A thin plate 3 mm in front of the end cap (its plane is y = const, x_T = world x) covering
  // the tag's +x half: x from the tag centre to 10 cm beyond, the tag's whole height.
  const cam::TagPlacement& t6 = *scenario.cameras.front().tags.FindTag(6);
  const Eigen::Isometry3d X_WT = X_WO * t6.X_OT;
  ASSERT_LT((X_WT.linear().col(0) - Eigen::Vector3d::UnitX()).norm(), 1e-9);
  OccluderPose plate;
  plate.half_extents_m = Eigen::Vector3d(0.05, 0.001, 0.08);
  plate.X_WS.translation() = X_WT.translation() + Eigen::Vector3d(0.05, -0.003, 0.0);
  b.Build(kin, X_WO, {plate}, &scene);
  const cam::RenderedFrame covered =
      renderer.Render(scene, X_WC, cam::RenderOutputs::kRgbDepthMask);
  const auto after =
      cam::ComputeTagVisibility(scenario.cameras.front().camera, scenario.cameras.front().tags,
                                X_CO, covered.mask, instance::kObject);
  const auto tag6_after =
      std::find_if(after.begin(), after.end(), [](const auto& v) { return v.id == 6; });
  EXPECT_NEAR(tag6_after->visible_fraction, 0.5 * tag6->visible_fraction, 0.08);
  EXPECT_GT(cv::countNonZero(covered.mask == instance::kOccluderBase), 100);
}

}  // namespace
}  // namespace vfg::cosim
