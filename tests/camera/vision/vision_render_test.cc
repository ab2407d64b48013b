// The vision pipeline on real renders from camera/render/ (OSMesa), at known poses: the same
// checks as on the synthetic images, with the renderer's own sampling, lighting and distortion.
#include <gtest/gtest.h>

#include <opencv2/aruco.hpp>
#include <opencv2/imgproc.hpp>

#include "camera/render/mesh.h"
#include "camera/render/renderer.h"
#include "camera/vision/vision_pipeline.h"
#include "vision_test_support.h"

namespace vfg::cam::testing {
namespace {

const std::filesystem::path kRoot = VFGRASP_SOURCE_ROOT;

// The project's default camera (intrinsics and distortion; the tests place it at the origin).
CameraConfig DefaultCameraFile() { return LoadCameraConfig(kRoot / "assets/cameras/default.yaml"); }

// The prism mesh with its tags at X_CO, the camera at the world origin, lit from the camera.
Scene PrismScene(const TagLayout& layout, const Eigen::Isometry3d& X_CO) {
  static const auto mesh = std::make_shared<const Mesh>(LoadObjMesh(kRoot / "assets/prism.obj"));
  Scene scene;
  scene.background_rgb = Eigen::Vector3f(0.25f, 0.25f, 0.27f);
  scene.light.frame = DirectionalLight::Frame::kCamera;
  scene.light.direction = Eigen::Vector3d(0.3, 0.4, 1.0);
  scene.shapes.push_back(SceneShape::MeshShape(mesh, X_CO, Material{{0.85f, 0.78f, 0.55f}}, 1));
  for (const TagPlacement& t : layout.tags) {
    SceneTag tag;
    tag.tag_id = t.id;
    tag.size_m = t.size_m;
    tag.X_WT = X_CO * t.X_OT;
    scene.tags.push_back(tag);
  }
  return scene;
}

std::string Why(const PoseResult& r) {
  const Unavailable* u = std::get_if<Unavailable>(&r);
  return u == nullptr ? "measurement" : std::string(EnumName(u->reason)) + ": " + u->detail;
}

TEST(VisionOnRenders, PrismPosesRecovered) {
  // Measured over these 18 poses (default camera, fx = 520): worst 0.48 mm / 0.14 deg.
  const CameraConfig cam = DefaultCameraFile();
  const TagLayout layout = PrismLayout();
  Renderer renderer(cam);
  VisionPipeline pipeline(VisionConfig{}, cam, layout);
  int accepted = 0, multi = 0;
  double worst_t = 0.0, worst_r = 0.0;
  for (const Eigen::Isometry3d& X_CO : PrismPoses()) {
    const RenderedFrame frame =
        renderer.Render(PrismScene(layout, X_CO), Eigen::Isometry3d::Identity());
    PoseEstimatorState state;
    const PoseResult r = pipeline.Process(frame.rgb, 0, std::nullopt, &state);
    const ObjectPoseMeasurement* m = Measurement(r);
    if (m == nullptr) continue;
    ++accepted;
    multi += m->tag_ids.size() > 1;
    const double et = TranslationErrorMm(m->X_CO, X_CO), er = RotationErrorDeg(m->X_CO, X_CO);
    EXPECT_LT(et, 3.0 * 1000.0 * m->translation_sigma_m + 0.2);
    EXPECT_LT(er, 3.0 * m->rotation_sigma_deg + 0.1);
    worst_t = std::max(worst_t, et);
    worst_r = std::max(worst_r, er);
  }
  EXPECT_GE(accepted, 16);
  EXPECT_GE(multi, 10);
  EXPECT_LT(worst_t, 1.0);
  EXPECT_LT(worst_r, 0.3);
  RecordProperty("worst_translation_mm", std::to_string(worst_t));
  RecordProperty("worst_rotation_deg", std::to_string(worst_r));
}

TEST(VisionOnRenders, DistortedRendersAreUndistortedBeforePnP) {
  // A tagged plate near the image corners of a camera with barrel distortion, rendered with
  // it (the renderer remaps exactly by the camera model).
  CameraConfig cam = DefaultCameraFile();
  cam.distortion = DistortedCamera().distortion;
  Renderer renderer(cam);
  const TagLayout layout = SingleTagLayout(21, 0.1);
  VisionPipeline pipeline(VisionConfig{}, cam, layout);
  double worst = 0.0;
  for (const Eigen::Vector3d& p :
       {Eigen::Vector3d(-0.3, -0.2, 0.9), Eigen::Vector3d(0.3, 0.22, 0.9),
        Eigen::Vector3d(0.32, -0.2, 0.95)}) {
    const Eigen::Isometry3d X_CT = Pose(p, {0.35, -0.3, 0.2});
    Scene scene;
    scene.light.frame = DirectionalLight::Frame::kCamera;
    scene.light.direction = Eigen::Vector3d(0.2, 0.3, 1.0);
    SceneTag tag;
    tag.tag_id = 21;
    tag.size_m = 0.1;
    tag.X_WT = X_CT;
    scene.tags.push_back(tag);
    scene.shapes.push_back(SceneShape::Box({0.12, 0.12, 0.005},
                                           X_CT * Pose({0, 0, 0.006}, {0, 0, 0}),
                                           Material{{0.5f, 0.5f, 0.5f}}, 1));
    const RenderedFrame frame = renderer.Render(scene, Eigen::Isometry3d::Identity());
    PoseEstimatorState state;
    const PoseResult r = pipeline.Process(frame.rgb, 0, std::nullopt, &state);
    const ObjectPoseMeasurement* m = Measurement(r);
    ASSERT_NE(m, nullptr) << Why(r);
    const double et = TranslationErrorMm(m->X_CO, X_CT);
    EXPECT_LT(et, 3.0 * 1000.0 * m->translation_sigma_m + 0.2);
    worst = std::max(worst, et);
  }
  EXPECT_LT(worst, 2.0);
  RecordProperty("worst_translation_mm", std::to_string(worst));
}

TEST(VisionOnRenders, FingertipOverATagIsRejectedOrHarmless) {
  // A fingertip-sized sphere (r = 35 mm) 3 cm in front of tag 0, slid across it along the line
  // of sight: every accepted measurement is within 5 mm / 3 deg.
  const CameraConfig cam = DefaultCameraFile();
  const TagLayout layout = PrismLayout();
  Renderer renderer(cam);
  VisionPipeline pipeline(VisionConfig{}, cam, layout);
  const Eigen::Isometry3d X_CO = PrismPoses()[7];  // face 2 toward the camera, 1.1 m
  const TagPlacement& tag = *layout.FindTag(0);
  int trials = 0, accepted = 0, used = 0;
  for (double s = -0.09; s <= 0.09; s += 0.015) {
    Scene scene = PrismScene(layout, X_CO);
    const Eigen::Isometry3d X_CT = X_CO * tag.X_OT;
    // On the line of sight to a point of the tag, 3 cm clear of it.
    const Eigen::Vector3d on_tag = X_CT * Eigen::Vector3d(s, 0.3 * s, 0.0);
    const Eigen::Vector3d centre = on_tag - (0.03 + 0.035) * on_tag.normalized();
    scene.shapes.push_back(
        SceneShape::Sphere(0.035, Pose(centre, {0, 0, 0}), Material{{0.7f, 0.55f, 0.5f}}, 2));
    const RenderedFrame frame = renderer.Render(scene, Eigen::Isometry3d::Identity());
    PoseEstimatorState state;
    const PoseResult r = pipeline.Process(frame.rgb, 0, std::nullopt, &state);
    if (const ObjectPoseMeasurement* m = Measurement(r)) {
      ++accepted;
      used += std::count(m->tag_ids.begin(), m->tag_ids.end(), 0) > 0;
      EXPECT_LT(TranslationErrorMm(m->X_CO, X_CO), 5.0) << s;
      EXPECT_LT(RotationErrorDeg(m->X_CO, X_CO), 3.0) << s;
    }
    if (std::abs(s) < 0.03) {
      // The sphere is in front of the tag: the mask shows it over the tag's centre.
      const Eigen::Vector3d c = X_CT.translation();
      const int u =
          static_cast<int>(std::lround(cam.intrinsics.fx * c.x() / c.z() + cam.intrinsics.cx));
      const int v =
          static_cast<int>(std::lround(cam.intrinsics.fy * c.y() / c.z() + cam.intrinsics.cy));
      const RenderedFrame masked =
          renderer.Render(scene, Eigen::Isometry3d::Identity(), RenderOutputs::kRgbDepthMask);
      EXPECT_EQ(masked.mask.at<std::uint16_t>(v, u), 2);
    }
    ++trials;
  }
  EXPECT_GE(trials, 12);
  RecordProperty("accepted", std::to_string(accepted));
  RecordProperty("accepted_using_the_covered_tag", std::to_string(used));
}

TEST(VisionOnRenders, ArucoFindsTheSameTagsAndCorners) {
  const CameraConfig cam = DefaultCameraFile();
  const TagLayout layout = PrismLayout();
  Renderer renderer(cam);
  // Full resolution, as aruco's AprilTag quad detection runs by default.
  DetectorConfig full;
  full.decimate = 1.0;
  TagDetector detector(full);
  const cv::Ptr<cv::aruco::Dictionary> dictionary =
      cv::aruco::getPredefinedDictionary(cv::aruco::DICT_APRILTAG_36h11);
  const cv::Ptr<cv::aruco::DetectorParameters> params = cv::aruco::DetectorParameters::create();
  params->cornerRefinementMethod = cv::aruco::CORNER_REFINE_APRILTAG;
  int compared = 0, disagreements = 0;
  for (const Eigen::Isometry3d& X_CO : PrismPoses()) {
    const RenderedFrame frame =
        renderer.Render(PrismScene(layout, X_CO), Eigen::Isometry3d::Identity());
    cv::Mat grey;
    cv::cvtColor(frame.rgb, grey, cv::COLOR_BGR2GRAY);
    std::vector<TagDetection> ours;
    ASSERT_TRUE(detector.Detect(grey, &ours).ok);
    std::vector<std::vector<cv::Point2f>> corners;
    std::vector<int> theirs;
    cv::aruco::detectMarkers(grey, dictionary, corners, theirs, params);
    for (std::size_t j = 0; j < theirs.size(); ++j) {
      const auto it = std::find_if(ours.begin(), ours.end(),
                                   [&](const TagDetection& d) { return d.id == theirs[j]; });
      ASSERT_NE(it, ours.end()) << "aruco found tag " << theirs[j] << ", we did not";
      // aruco's corner order {1, 0, 3, 2} and its AprilTag refinement's +0.5 px convention.
      const int order[4] = {1, 0, 3, 2};
      for (int k = 0; k < 4; ++k) {
        const cv::Point2d c = cv::Point2d(corners[j][order[k]]) - cv::Point2d(0.5, 0.5);
        const Eigen::Vector3d p = X_CO * TagCornersInObject(*layout.FindTag(theirs[j]))[k];
        const cv::Point2d truth(cam.intrinsics.fx * p.x() / p.z() + cam.intrinsics.cx,
                                cam.intrinsics.fy * p.y() / p.z() + cam.intrinsics.cy);
        // Where they differ by a pixel or more, ours must be the one nearer the truth (seen:
        // aruco 2.5 px off on one oblique tag, ours 0.3 px).
        if (cv::norm(c - it->corners[k]) >= 1.0) {
          ++disagreements;
          EXPECT_LT(cv::norm(it->corners[k] - truth), cv::norm(c - truth))
              << "tag " << theirs[j] << " corner " << k;
          EXPECT_LT(cv::norm(it->corners[k] - truth), 0.8)
              << "tag " << theirs[j] << " corner " << k;
        }
      }
      ++compared;
    }
    EXPECT_EQ(theirs.size(), ours.size());
  }
  EXPECT_GE(compared, 30);
  EXPECT_LE(disagreements, compared * 4 / 10);  // corners, out of 4 per tag: at most 10 %
  RecordProperty("corners_differing_by_1px_or_more", std::to_string(disagreements));
}

}  // namespace
}  // namespace vfg::cam::testing
