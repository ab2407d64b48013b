// Rendered tag36h11 markers must be found by the AprilTag detector with the right id and with
// corners where the tag's geometry projects.
#include <apriltag/apriltag.h>
#include <apriltag/tag36h11.h>
#include <gtest/gtest.h>

#include <map>
#include <opencv2/imgproc.hpp>
#include <set>

#include "camera/render/mesh.h"
#include "camera/render/renderer.h"
#include "camera/tag_layout.h"
#include "render_test_support.h"

namespace vfg::cam {
namespace {

using test::Pose;
using test::Rot;
using test::TestCamera;

struct Detection {
  int id = -1;
  int hamming = 0;
  std::array<Eigen::Vector2d, 4> corners;  // OpenCV pixel convention
};

// Runs the apriltag C detector on a BGR image.
std::vector<Detection> Detect(const cv::Mat& bgr) {
  cv::Mat grey;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  apriltag_family_t* family = tag36h11_create();
  apriltag_detector_t* detector = apriltag_detector_create();
  apriltag_detector_add_family(detector, family);
  detector->quad_decimate = 1.0f;
  detector->nthreads = 1;
  image_u8_t image{grey.cols, grey.rows, static_cast<int32_t>(grey.step), grey.data};
  zarray_t* found = apriltag_detector_detect(detector, &image);
  std::vector<Detection> out;
  for (int i = 0; i < zarray_size(found); ++i) {
    apriltag_detection_t* d = nullptr;
    zarray_get(found, i, &d);
    Detection det;
    det.id = d->id;
    det.hamming = d->hamming;
    // AprilTag reports corners 0.5 px off OpenCV's pixel-centre convention.
    for (int c = 0; c < 4; ++c)
      det.corners[c] = Eigen::Vector2d(d->p[c][0] - 0.5, d->p[c][1] - 0.5);
    out.push_back(det);
  }
  apriltag_detections_destroy(found);
  apriltag_detector_destroy(detector);
  tag36h11_destroy(family);
  return out;
}

Eigen::Vector2d Project(const Intrinsics& k, const Eigen::Vector3d& p_C) {
  return {k.fx * p_C.x() / p_C.z() + k.cx, k.fy * p_C.y() / p_C.z() + k.cy};
}

struct TagCase {
  int id;
  double size_m;
  Eigen::Isometry3d X_CT;  // camera = world here
};

TEST(TagRender, RenderedTagsAreDetectedWithTheirIdAndCorners) {
  const CameraConfig camera = TestCamera(640, 480, 600.0, 600.0, 319.5, 239.5);
  const std::vector<TagCase> cases = {
      {0, 0.10, Pose({0.0, 0.0, 0.8})},                          // frontal
      {17, 0.10, Pose({0.1, -0.05, 1.0}, Rot(0.8, {1, 0, 0}))},  // 46 deg tilt
      {123, 0.09, Pose({-0.15, 0.1, 1.2}, Rot(0.5, {0, 0, 1}) * Rot(0.6, {0, 1, 0}))},
      {586, 0.10, Pose({0.3, 0.2, 2.0}, Rot(-0.4, {1, 1, 0}))},  // ~30 px
  };
  Renderer renderer(camera);
  double worst = 0.0;
  for (const TagCase& c : cases) {
    // The tag printed on a grey plate just behind it (z_T points into the plate).
    Scene scene;
    SceneTag tag;
    tag.tag_id = c.id;
    tag.size_m = c.size_m;
    tag.X_WT = c.X_CT;
    tag.instance_id = 1;
    scene.tags.push_back(tag);
    scene.shapes.push_back(SceneShape::Box({0.15, 0.15, 0.005}, c.X_CT * Pose({0, 0, 0.006}),
                                           Material{{0.5f, 0.5f, 0.5f}}, 1));
    const RenderedFrame frame =
        renderer.Render(scene, Eigen::Isometry3d::Identity(), RenderOutputs::kRgbDepthMask);
    const std::vector<Detection> found = Detect(frame.rgb);
    ASSERT_EQ(found.size(), 1u) << "tag " << c.id;
    EXPECT_EQ(found[0].id, c.id);
    EXPECT_EQ(found[0].hamming, 0);
    const std::array<Eigen::Vector3d, 4> corners_T = TagCornersInTag(c.size_m);
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector2d want = Project(camera.intrinsics, c.X_CT * corners_T[i]);
      worst = std::max(worst, (found[0].corners[i] - want).norm());
      EXPECT_LT((found[0].corners[i] - want).norm(), 0.8)
          << "tag " << c.id << " corner " << i << " at " << found[0].corners[i].transpose()
          << " expected " << want.transpose();
    }
    // The tag carries the instance id of what it is printed on.
    const Eigen::Vector2d centre = Project(camera.intrinsics, c.X_CT.translation());
    EXPECT_EQ(frame.mask.at<std::uint16_t>(static_cast<int>(std::lround(centre.y())),
                                           static_cast<int>(std::lround(centre.x()))),
              1);
  }
  RecordProperty("worst_corner_error_px", std::to_string(worst));
}

TEST(TagRender, PrismTagsFromTheLayoutAreDetected) {
  const std::string root = VFGRASP_SOURCE_ROOT;
  const auto prism = std::make_shared<const Mesh>(LoadObjMesh(root + "/assets/prism.obj"));
  const TagLayout layout = LoadTagLayout(root + "/assets/prism_tags.yaml");
  const Eigen::Isometry3d X_WO = Pose({0.1, 0.2, 0.3}, Rot(0.3, {0, 0, 1}));
  Scene scene;
  scene.shapes.push_back(SceneShape::MeshShape(prism, X_WO, Material{{0.85f, 0.78f, 0.55f}}, 1));
  for (const TagPlacement& t : layout.tags) {
    SceneTag tag;
    tag.tag_id = t.id;
    tag.size_m = t.size_m;
    tag.X_WT = X_WO * t.X_OT;
    tag.instance_id = 1;
    scene.tags.push_back(tag);
  }
  // Looking at face 2 (normal ~ +x of the prism), which carries tags 0 and 1.
  const CameraConfig camera = TestCamera(640, 480, 600.0, 600.0, 319.5, 239.5);
  const Eigen::Isometry3d X_WC =
      LookAt(X_WO * Eigen::Vector3d(1.3, 0.05, 0.4), X_WO.translation(), X_WO.linear().col(2));
  Renderer renderer(camera);
  const RenderedFrame frame = renderer.Render(scene, X_WC, RenderOutputs::kRgb);
  const std::vector<Detection> found = Detect(frame.rgb);
  std::set<int> ids;
  for (const Detection& d : found) {
    ids.insert(d.id);
    const TagPlacement* t = layout.FindTag(d.id);
    ASSERT_NE(t, nullptr);
    const std::array<Eigen::Vector3d, 4> corners_O = TagCornersInObject(*t);
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector2d want =
          Project(camera.intrinsics, X_WC.inverse() * (X_WO * corners_O[i]));
      EXPECT_LT((d.corners[i] - want).norm(), 0.8) << "tag " << d.id << " corner " << i;
    }
  }
  EXPECT_EQ(ids, (std::set<int>{0, 1}));
}

}  // namespace
}  // namespace vfg::cam
