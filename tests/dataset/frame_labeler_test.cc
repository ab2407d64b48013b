// Labels of single frames built by hand (the tagged prism rendered alone, with or without an
// occluder): masks against the render's own instance ids, the truncated silhouette against a
// render on a larger canvas, and each detector outcome on detections made up for the purpose.

#include "dataset/frame_labeler.h"

#include <gtest/gtest.h>

#include "camera/render/renderer.h"
#include "cosim/scenario.h"
#include "cosim/scene_builder.h"
#include "dataset_test_support.h"

namespace vfg::dataset {
namespace {

class Labeler : public ::testing::Test {
 protected:
  void SetUp() override {
    scenario = cosim::LoadScenario(testing::SourceRoot() / "experiments" / "fig4.yaml");
    camera = scenario.cameras.front().camera;
    object = testing::PaperPrism();
    bop = MakeBopModel(object);
    labeler =
        std::make_unique<FrameLabeler>(camera, object, scenario.cameras.front().tags, bop, config);
    renderer = std::make_unique<cam::Renderer>(camera);
    X_WO.translation() = scenario.initial.object_position;
    // Looking at face 2 (tags 0 and 1) from 1.2 m along its normal, a little from above.
    const Eigen::Vector3d n(0.96592583, 0.0, 0.25881905);
    X_WC = cam::LookAt(X_WO.translation() + 1.2 * n + Eigen::Vector3d(0, 0, 0.1),
                       X_WO.translation(), Eigen::Vector3d::UnitZ());
  }

  // The prism (and an occluder box of these half-extents at `occluder_at`) through the camera.
  cosim::CapturedFrame Frame(const Eigen::Isometry3d& X_WC_frame,
                             const std::optional<Eigen::Vector3d>& occluder_at = {},
                             const Eigen::Vector3d& occluder_half = Eigen::Vector3d(0.05, 0.05,
                                                                                    0.01)) {
    cam::Scene scene = PrismScene();
    if (occluder_at) {
      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
      X.translation() = *occluder_at;
      X.linear() = X_WC_frame.linear();  // square to the camera
      scene.shapes.push_back(cam::SceneShape::Box(occluder_half, X, {}, 10));
    }
    cosim::CapturedFrame f;
    f.index = 0;
    f.X_WC = X_WC_frame;
    f.X_WO_true = X_WO;
    renderer->Render(scene, X_WC_frame, cam::RenderOutputs::kRgbDepthMask, &f.image);
    f.result = cam::Unavailable{0, cam::UnavailableReason::kNoTag, "", {}};
    return f;
  }
  cam::Scene PrismScene() const {
    cam::Scene scene;
    scene.shapes.push_back(cam::SceneShape::MeshShape(cosim::RenderMesh(object.mesh), X_WO, {}, 1));
    for (const cam::TagPlacement& tag : scenario.cameras.front().tags.tags) {
      cam::SceneTag s;
      s.tag_id = tag.id;
      s.size_m = tag.size_m;
      s.X_WT = X_WO * tag.X_OT;
      scene.tags.push_back(s);
    }
    return scene;
  }
  // A detection of `id` with these corners.
  static cam::TagDetection Detection(int id, const std::array<Eigen::Vector2d, 4>& corners,
                                     const Eigen::Vector2d& shift = Eigen::Vector2d::Zero()) {
    cam::TagDetection d;
    d.id = id;
    d.decision_margin = 80.0;
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();
    for (int c = 0; c < 4; ++c) {
      const Eigen::Vector2d q = corners[static_cast<std::size_t>(c)] + shift;
      d.corners[static_cast<std::size_t>(c)] = cv::Point2d(q.x(), q.y());
      centre += q / 4;
    }
    d.centre = cv::Point2d(centre.x(), centre.y());
    return d;
  }
  static int Count(const cv::Mat& m) { return cv::countNonZero(m); }

  cosim::Scenario scenario;
  cam::CameraConfig camera;
  model::RigidObjectModel object;
  BopModel bop;
  DatasetConfig config;
  std::unique_ptr<FrameLabeler> labeler;
  std::unique_ptr<cam::Renderer> renderer;
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity(), X_WC = Eigen::Isometry3d::Identity();
};

TEST_F(Labeler, UnoccludedMasksAreTheRendersObjectPixels) {
  const cosim::CapturedFrame f = Frame(X_WC);
  const FrameLabels& l = labeler->Label(f, control::ControlMode::kObject, {});
  const cv::Mat object_pixels = f.image.mask == cosim::instance::kObject;
  ASSERT_GT(Count(object_pixels), 5000);
  EXPECT_EQ(Count(l.mask != object_pixels), 0);
  EXPECT_EQ(Count(l.mask_visib != object_pixels), 0);
  EXPECT_EQ(l.info.px_count_all, Count(object_pixels));
  EXPECT_EQ(l.info.px_count_visib, l.info.px_count_all);
  EXPECT_EQ(l.info.px_count_valid, l.info.px_count_all);
  EXPECT_DOUBLE_EQ(l.info.visib_fract, 1.0);
  // BOP's box: [x_min, y_min, x_max - x_min, y_max - y_min].
  const cv::Rect r = cv::boundingRect(object_pixels);
  EXPECT_EQ(l.info.bbox_obj, (std::array<int, 4>{r.x, r.y, r.width - 1, r.height - 1}));
  EXPECT_EQ(l.info.bbox_visib, l.info.bbox_obj);
  // Depth in units of 0.1 mm, 0 where nothing is.
  for (int y = 0; y < f.image.depth.rows; y += 7)
    for (int x = 0; x < f.image.depth.cols; x += 7) {
      const float z = f.image.depth.at<float>(y, x);
      const int d = l.depth.at<std::uint16_t>(y, x);
      if (z == 0.0f)
        EXPECT_EQ(d, 0);
      else
        EXPECT_NEAR(d, z * 1e4, 0.5001);
    }
  // The model frame M: the body frame moved to the bounding-box centre.
  EXPECT_TRUE(
      (l.X_CM.translation() - (X_WC.inverse() * X_WO * bop.X_OM).translation()).isZero(1e-12));
}

TEST_F(Labeler, AnOccluderLeavesTheMaskAndShrinksMaskVisib) {
  const FrameLabels clear = labeler->Label(Frame(X_WC), control::ControlMode::kObject, {});
  const cv::Mat clear_mask = clear.mask.clone();
  // A box between the camera and the prism's centre, covering part of it.
  const Eigen::Vector3d between = 0.6 * X_WC.translation() + 0.4 * X_WO.translation();
  const cosim::CapturedFrame f = Frame(X_WC, between);
  const FrameLabels& l = labeler->Label(f, control::ControlMode::kObject, {});
  EXPECT_EQ(Count(l.mask != clear_mask), 0);
  EXPECT_EQ(Count(l.mask_visib & ~l.mask), 0);
  EXPECT_EQ(Count(l.mask_visib != (f.image.mask == cosim::instance::kObject)), 0);
  EXPECT_LT(l.info.px_count_visib, l.info.px_count_all - 1000);
  EXPECT_EQ(l.info.px_count_visib, Count(l.mask_visib));
  EXPECT_DOUBLE_EQ(l.info.visib_fract, static_cast<double>(Count(l.mask_visib)) / Count(l.mask));
  // Depth covers the occluder too: every silhouette pixel has a valid depth.
  EXPECT_EQ(l.info.px_count_valid, l.info.px_count_all);
}

TEST_F(Labeler, TruncatedSilhouetteCountsAsOnALargerCanvas) {
  // Close up: the prism runs out of the image.
  Eigen::Isometry3d near = X_WC;
  near.translation() = X_WO.translation() + 0.45 * (X_WC.translation() - X_WO.translation());
  const cosim::CapturedFrame f = Frame(near);
  const FrameLabels& l = labeler->Label(f, control::ControlMode::kObject, {});
  EXPECT_EQ(labeler->truncated_frames(), 1);
  // BOP's reference: the object alone on a 3W x 3H canvas with the principal point moved.
  cam::CameraConfig big = camera;
  big.intrinsics.width *= 3;
  big.intrinsics.height *= 3;
  big.intrinsics.cx += camera.intrinsics.width;
  big.intrinsics.cy += camera.intrinsics.height;
  cam::Renderer large(big);
  const cam::RenderedFrame r = large.Render(PrismScene(), near, cam::RenderOutputs::kRgbDepthMask);
  const cv::Mat all = r.mask == cosim::instance::kObject;
  const int reference = Count(all);
  ASSERT_GT(reference, Count(l.mask) + 2000);  // really truncated
  EXPECT_NEAR(static_cast<double>(l.info.px_count_all), reference, 0.005 * reference);
  const cv::Rect box = cv::boundingRect(all);
  const std::array<int, 4> expected = {box.x - camera.intrinsics.width,
                                       box.y - camera.intrinsics.height, box.width - 1,
                                       box.height - 1};
  for (int i = 0; i < 4; ++i)
    EXPECT_NEAR(l.info.bbox_obj[static_cast<std::size_t>(i)], expected[static_cast<std::size_t>(i)],
                1)
        << i;
  EXPECT_NEAR(l.info.visib_fract, static_cast<double>(Count(l.mask_visib)) / reference, 0.005);
}

TEST_F(Labeler, DetectorOutcomes) {
  cosim::CapturedFrame f = Frame(X_WC);
  const std::vector<cam::TagVisibility> truth =
      cam::ComputeTagVisibility(camera, scenario.cameras.front().tags, X_WC.inverse() * X_WO,
                                f.image.mask, cosim::instance::kObject);
  ASSERT_TRUE(truth[0].faces_camera && truth[1].faces_camera);
  ASSERT_GE(truth[0].visible_fraction, 0.99);
  ASSERT_GE(truth[1].visible_fraction, 0.99);
  ASSERT_FALSE(truth[4].faces_camera);
  // Tag 0 found where it is; tag 1's place decoded as id 4; id 30 in the empty corner.
  f.detections = {Detection(0, truth[0].corners_px), Detection(4, truth[1].corners_px),
                  Detection(30, {Eigen::Vector2d(10, 10), Eigen::Vector2d(30, 10),
                                 Eigen::Vector2d(30, 30), Eigen::Vector2d(10, 30)})};
  const FrameLabels& l = labeler->Label(f, control::ControlMode::kObject, {});
  ASSERT_EQ(l.detections.size(), 3u);
  EXPECT_EQ(l.detections[0].outcome, outcome::kCorrect);
  EXPECT_EQ(l.detections[0].on_tag, 0);
  EXPECT_NEAR(l.detections[0].corner_rms_error_px, 0.0, 1e-9);
  EXPECT_LT(l.detections[0].translation_error_mm, 0.5);
  EXPECT_LT(l.detections[0].rotation_error_deg, 0.2);
  EXPECT_EQ(l.detections[1].outcome, outcome::kWrong);
  EXPECT_EQ(l.detections[1].on_tag, 1);
  EXPECT_EQ(l.detections[2].outcome, outcome::kFalsePositive);
  EXPECT_EQ(l.detections[2].on_tag, -1);
  EXPECT_EQ(l.tags[0].outcome, outcome::kCorrect);
  EXPECT_EQ(l.tags[0].detection, 0);
  EXPECT_EQ(l.tags[1].outcome, outcome::kWrong);
  EXPECT_EQ(l.tags[4].outcome, outcome::kNotVisible);
  EXPECT_EQ(l.pose.outcome, outcome::kMissed);  // tags in full view, no pose

  // Tag 1 with its corners 15 px off; tag 0 not found.
  f.detections = {Detection(1, truth[1].corners_px, Eigen::Vector2d(15, 0))};
  const FrameLabels& m = labeler->Label(f, control::ControlMode::kObject, {});
  EXPECT_EQ(m.detections[0].outcome, outcome::kCorrupted);
  EXPECT_NEAR(m.detections[0].corner_rms_error_px, 15.0, 1e-9);
  EXPECT_EQ(m.tags[1].outcome, outcome::kCorrupted);
  EXPECT_EQ(m.tags[0].outcome, outcome::kMissed);
}

TEST_F(Labeler, PoseOutcomes) {
  cosim::CapturedFrame f = Frame(X_WC);
  const Eigen::Isometry3d X_CO = X_WC.inverse() * X_WO;
  cam::ObjectPoseMeasurement m;
  m.X_CO = X_CO;
  m.tag_ids = {0, 1};
  f.result = m;
  const FrameLabels& a = labeler->Label(f, control::ControlMode::kObject, {});
  EXPECT_EQ(a.pose.outcome, outcome::kCorrect);
  EXPECT_NEAR(a.pose.translation_error_mm, 0.0, 1e-6);
  EXPECT_TRUE(a.pose.X_CM_estimated.isApprox(a.X_CM, 1e-12));
  // 10 mm off (the threshold is 5 mm).
  m.X_CO.translation() += Eigen::Vector3d(0.006, 0.0, 0.008);
  f.result = m;
  const FrameLabels& b = labeler->Label(f, control::ControlMode::kObject, {});
  EXPECT_EQ(b.pose.outcome, outcome::kCorrupted);
  EXPECT_NEAR(b.pose.translation_error_mm, 10.0, 1e-6);
  // The prism hidden behind a large box: no pose is right ("none"), a pose is a false positive.
  const Eigen::Vector3d between = 0.5 * X_WC.translation() + 0.5 * X_WO.translation();
  cosim::CapturedFrame hidden = Frame(X_WC, between, Eigen::Vector3d(0.5, 0.5, 0.01));
  const FrameLabels& c = labeler->Label(hidden, control::ControlMode::kVirtualFrame, {});
  EXPECT_EQ(c.info.px_count_visib, 0);
  EXPECT_EQ(c.info.bbox_obj, (std::array<int, 4>{-1, -1, -1, -1}));  // BOP: no visible pixel
  EXPECT_EQ(c.pose.outcome, outcome::kNone);
  EXPECT_EQ(c.mode, control::ControlMode::kVirtualFrame);
  hidden.result = m;
  EXPECT_EQ(labeler->Label(hidden, control::ControlMode::kObject, {}).pose.outcome,
            outcome::kFalsePositive);
}

}  // namespace
}  // namespace vfg::dataset
