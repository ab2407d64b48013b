#include "camera/render/renderer.h"

#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <string>

#include "core/error.h"
#include "render_test_support.h"

namespace vfg::cam {
namespace {

using test::CastPixel;
using test::Centroid;
using test::Flat;
using test::Pose;
using test::Rot;
using test::TestCamera;

// Projection of world points with OpenCV (the reference for where things must appear).
std::vector<cv::Point2d> ProjectWithOpenCv(const std::vector<Eigen::Vector3d>& p_W,
                                           const Eigen::Isometry3d& X_WC, const CameraConfig& c) {
  const Eigen::Isometry3d X_CW = X_WC.inverse();
  cv::Mat R(3, 3, CV_64F), rvec, tvec(3, 1, CV_64F);
  for (int i = 0; i < 3; ++i) {
    tvec.at<double>(i) = X_CW.translation()[i];
    for (int j = 0; j < 3; ++j) R.at<double>(i, j) = X_CW.linear()(i, j);
  }
  cv::Rodrigues(R, rvec);
  const Intrinsics& k = c.intrinsics;
  const cv::Matx33d K(k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1);
  const Eigen::Matrix<double, 5, 1> d = c.distortion.Coefficients();
  const std::vector<double> D(d.data(), d.data() + 5);
  std::vector<cv::Point3d> object;
  for (const auto& p : p_W) object.emplace_back(p.x(), p.y(), p.z());
  std::vector<cv::Point2d> image;
  cv::projectPoints(object, rvec, tvec, K, D, image);
  return image;
}

// Small unlit white spheres (about 5 px radius) on black at points spread over the image, each
// with its own instance id; their blobs' centroids in the colour image (brightness-weighted) and
// in the mask must be where cv::projectPoints puts the sphere centres, within 0.5 px in colour
// and `mask_tolerance_px` in the mask.
void ExpectMarkersWhereOpenCvProjects(const CameraConfig& camera, double mask_tolerance_px) {
  const Eigen::Isometry3d X_WC = LookAt({0.4, -1.6, 0.9}, {0.0, 0.1, 0.1}, {0, 0, 1});
  const Intrinsics& k = camera.intrinsics;
  Scene scene;
  scene.background_rgb.setZero();
  std::vector<Eigen::Vector3d> centres_W;
  // Place markers on a grid of pixels (a rough pinhole guess is enough to keep them in view;
  // the expected pixel comes from OpenCV).
  std::uint16_t id = 1;
  for (double fu : {0.06, 0.3, 0.5, 0.7, 0.94}) {
    for (double fv : {0.07, 0.5, 0.93}) {
      const double z = 0.9 + 1.5 * fu * fv;
      const Eigen::Vector3d p_C(z * (fu * k.width - k.cx) / k.fx, z * (fv * k.height - k.cy) / k.fy,
                                z);
      centres_W.push_back(X_WC * p_C);
      scene.shapes.push_back(SceneShape::Sphere(5.0 * z / k.fx, Pose(centres_W.back()),
                                                Flat({1.0f, 1.0f, 1.0f}), id++));
    }
  }
  Renderer renderer(camera);
  const RenderedFrame frame = renderer.Render(scene, X_WC, RenderOutputs::kRgbDepthMask);
  const std::vector<cv::Point2d> expected = ProjectWithOpenCv(centres_W, X_WC, camera);

  cv::Mat grey;
  cv::cvtColor(frame.rgb, grey, cv::COLOR_BGR2GRAY);
  double worst_rgb = 0.0, worst_mask = 0.0;
  for (std::size_t i = 0; i < centres_W.size(); ++i) {
    const Eigen::Vector2d want(expected[i].x, expected[i].y);
    // Colour: brightness-weighted centroid in a window around the expected pixel.
    const cv::Rect window =
        cv::Rect(static_cast<int>(want.x()) - 15, static_cast<int>(want.y()) - 15, 31, 31) &
        cv::Rect(0, 0, k.width, k.height);
    const cv::Moments moments = cv::moments(grey(window));
    ASSERT_GT(moments.m00, 255.0 * 20)
        << "marker " << i << " not visible near " << want.transpose();
    const Eigen::Vector2d from_rgb(moments.m10 / moments.m00 + window.x,
                                   moments.m01 / moments.m00 + window.y);
    // Mask: pixels with this marker's id.
    const std::optional<Eigen::Vector2d> from_mask =
        Centroid(frame.mask == static_cast<std::uint16_t>(i + 1));
    ASSERT_TRUE(from_mask);
    EXPECT_LT((from_rgb - want).norm(), 0.5)
        << "marker " << i << " rgb " << from_rgb.transpose() << " expected " << want.transpose();
    EXPECT_LT((*from_mask - want).norm(), mask_tolerance_px) << "marker " << i;
    worst_rgb = std::max(worst_rgb, (from_rgb - want).norm());
    worst_mask = std::max(worst_mask, (*from_mask - want).norm());
  }
  ::testing::Test::RecordProperty("worst_rgb_centroid_error_px", std::to_string(worst_rgb));
  ::testing::Test::RecordProperty("worst_mask_centroid_error_px", std::to_string(worst_mask));
}

TEST(Renderer, PointsLandWhereProjectPointsSays) {
  ExpectMarkersWhereOpenCvProjects(TestCamera(640, 480, 610.0, 590.0, 318.4, 243.7), 0.5);
}

TEST(Renderer, PointsLandWhereProjectPointsSaysWithDistortion) {
  CameraConfig camera = TestCamera(640, 480, 610.0, 590.0, 318.4, 243.7);
  camera.distortion = Distortion{-0.28, 0.09, 0.0012, -0.0008, -0.01};
  // The mask is resampled nearest-neighbour through the distortion, which can move a blob by up
  // to half a pixel more; colour is resampled bilinearly.
  ExpectMarkersWhereOpenCvProjects(camera, 0.75);
}

TEST(Renderer, RowsAreNotFlippedAndChannelsAreBgr) {
  // World = camera frame: a thin red plate above the optical axis, a blue one to its right.
  const CameraConfig camera = TestCamera(320, 240, 300.0, 300.0, 159.5, 119.5);
  Scene scene;
  scene.background_rgb.setZero();
  scene.shapes.push_back(
      SceneShape::Box({0.1, 0.1, 0.001}, Pose({0.0, -0.5, 2.0}), Flat({1.0f, 0.0f, 0.0f}), 1));
  scene.shapes.push_back(
      SceneShape::Box({0.1, 0.1, 0.001}, Pose({0.6, 0.0, 2.0}), Flat({0.0f, 0.0f, 1.0f}), 2));
  Renderer renderer(camera);
  const RenderedFrame frame =
      renderer.Render(scene, Eigen::Isometry3d::Identity(), RenderOutputs::kRgb);
  std::vector<cv::Mat> bgr;
  cv::split(frame.rgb, bgr);
  const std::optional<Eigen::Vector2d> red = Centroid((bgr[2] > 200) & (bgr[0] < 50));
  const std::optional<Eigen::Vector2d> blue = Centroid((bgr[0] > 200) & (bgr[2] < 50));
  ASSERT_TRUE(red && blue);
  // y_C = -0.5 at z = 2 is 75 px above the centre row; x_C = 0.6 is 90 px right of centre.
  EXPECT_NEAR(red->y(), 119.5 - 75.0, 0.5);
  EXPECT_NEAR(red->x(), 159.5, 0.5);
  EXPECT_NEAR(blue->x(), 159.5 + 90.0, 0.5);
  EXPECT_NEAR(blue->y(), 119.5, 0.5);
  // Colour values are exact for unlit materials.
  const cv::Vec3b at_red =
      frame.rgb.at<cv::Vec3b>(static_cast<int>(red->y()), static_cast<int>(red->x()));
  EXPECT_EQ(at_red, cv::Vec3b(0, 0, 255));
}

// A grey plate facing the camera, lit edge-on by the key light (no Lambert term): its colour is
// albedo * (ambient_scale * ambient + diffuse * fill_intensity * cos) by hand, and a fill light
// of intensity 0 changes no byte.
TEST(Renderer, FillLightAndAmbientAddExactlyTheirTerms) {
  const CameraConfig camera = TestCamera(160, 120, 150.0, 150.0, 79.5, 59.5);
  Scene scene;
  scene.background_rgb.setZero();
  const Material grey{Eigen::Vector3f(0.5f, 0.5f, 0.5f), 0.2f, 0.6f, 0.0f, 32.0f};
  scene.shapes.push_back(SceneShape::Box({0.5, 0.5, 0.001}, Pose({0.0, 0.0, 2.0}), grey, 1));
  scene.light.direction = Eigen::Vector3d(1.0, 0.0, 0.0);  // along the plate: cos = 0
  Renderer renderer(camera);
  const auto centre = [&](const Scene& sc) {
    return renderer.Render(sc, Eigen::Isometry3d::Identity(), RenderOutputs::kRgb)
        .rgb.at<cv::Vec3b>(59, 79)[1];
  };
  const cv::Mat unlit =
      renderer.Render(scene, Eigen::Isometry3d::Identity(), RenderOutputs::kRgb).rgb.clone();
  EXPECT_NEAR(centre(scene), 255.0 * 0.5 * 0.2, 1.0);

  Scene filled = scene;
  filled.fill.direction = Eigen::Vector3d(0.0, 0.0, 1.0);  // from the camera into the scene
  filled.fill.intensity = 0.0f;
  EXPECT_EQ(
      cv::norm(renderer.Render(filled, Eigen::Isometry3d::Identity(), RenderOutputs::kRgb).rgb,
               unlit, cv::NORM_INF),
      0.0);
  filled.fill.intensity = 0.5f;
  EXPECT_NEAR(centre(filled), 255.0 * 0.5 * (0.2 + 0.6 * 0.5), 1.0);
  filled.fill.direction = Eigen::Vector3d(0.0, 1.0, 1.0);  // 45 degrees off the normal
  EXPECT_NEAR(centre(filled), 255.0 * 0.5 * (0.2 + 0.6 * 0.5 * std::sqrt(0.5)), 1.0);
  filled.fill.direction = Eigen::Vector3d(0.0, 0.0, -1.0);  // from behind the plate: no light
  EXPECT_NEAR(centre(filled), 255.0 * 0.5 * 0.2, 1.0);
  filled.ambient_scale = 2.0f;
  EXPECT_NEAR(centre(filled), 255.0 * 0.5 * 0.4, 1.0);

  Scene bad = scene;
  bad.fill.intensity = -1.0f;
  EXPECT_THROW(bad.Validate(), vfg::Error);
  bad = scene;
  bad.ambient_scale = std::nanf("");
  EXPECT_THROW(bad.Validate(), vfg::Error);
}

// A square plate 0.3 m above a floor, the key light slanting down: the floor pixels that the
// shadow darkens are exactly those whose floor point sees the plate on its way to the light
// (analytic), away from a 2-pixel band along the shadow's edge; without shadows none is dark.
TEST(Renderer, ShadowsDarkenExactlyTheShadowedPixelsOfAPlateOverAFloor) {
  const CameraConfig camera = TestCamera(320, 240, 260.0, 260.0, 159.5, 119.5);
  const Eigen::Isometry3d X_WC = LookAt({0.9, -1.1, 1.4}, {0.0, 0.0, 0.0}, {0, 0, 1});
  const Material floor{Eigen::Vector3f(0.8f, 0.8f, 0.8f), 0.25f, 0.75f, 0.0f, 32.0f};
  const double a = 0.15, h = 0.3;  // plate half-side and height
  Scene scene;
  scene.background_rgb.setZero();
  scene.shapes.push_back(SceneShape::Box({1.5, 1.5, 0.005}, Pose({0.0, 0.0, -0.005}), floor, 1));
  scene.shapes.push_back(SceneShape::Box({a, a, 0.005}, Pose({0.0, 0.0, h}), floor, 2));
  scene.light.direction = Eigen::Vector3d(0.3, 0.2, -1.0);
  const Eigen::Vector3d d = scene.light.direction.normalized();

  Renderer renderer(camera);
  const RenderedFrame plain = renderer.Render(scene, X_WC, RenderOutputs::kRgbDepthMask);
  scene.shadows = true;
  const RenderedFrame shaded = renderer.Render(scene, X_WC, RenderOutputs::kRgbDepthMask);
  const Intrinsics& k = camera.intrinsics;
  // The analytic shadow on the floor (z = 0), in the image.
  cv::Mat expected(k.height, k.width, CV_8U, cv::Scalar(0)), floor_px = expected.clone();
  for (int v = 0; v < k.height; ++v)
    for (int u = 0; u < k.width; ++u) {
      if (shaded.mask.at<std::uint16_t>(v, u) != 1) continue;
      const Eigen::Vector3d ray = test::PixelRay(k, X_WC, u, v);
      const Eigen::Vector3d o = X_WC.translation();
      const Eigen::Vector3d p = o + ray * (-o.z() / ray.z());   // on the floor
      const Eigen::Vector3d q = p + d * ((h - p.z()) / d.z());  // toward the light, at h
      floor_px.at<std::uint8_t>(v, u) = 255;
      if (std::abs(q.x()) < a && std::abs(q.y()) < a) expected.at<std::uint8_t>(v, u) = 255;
    }
  ASSERT_GT(cv::countNonZero(expected), 500) << "the shadow must be in view";
  // Shadowed: the colour of the ambient term alone (0.8 * 0.25); lit: far brighter.
  cv::Mat grey_shaded, grey_plain;
  cv::cvtColor(shaded.rgb, grey_shaded, cv::COLOR_BGR2GRAY);
  cv::cvtColor(plain.rgb, grey_plain, cv::COLOR_BGR2GRAY);
  const double dark = 255.0 * 0.8 * 0.25;
  const cv::Mat got = (grey_shaded < dark + 3.0) & floor_px;
  EXPECT_EQ(cv::countNonZero((grey_plain < dark + 3.0) & floor_px), 0);
  // Pixels within 2 px of the analytic edge may go either way.
  cv::Mat inside, outside;
  const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_RECT, {5, 5});
  cv::erode(expected, inside, kernel);
  cv::dilate(expected, outside, kernel);
  const int missed = cv::countNonZero(inside & ~got & floor_px);
  const int extra = cv::countNonZero(got & ~outside);
  EXPECT_EQ(missed, 0) << "shadowed floor pixels left lit";
  EXPECT_EQ(extra, 0) << "lit floor pixels darkened";
  // Lit pixels keep their colour exactly; the plate itself (facing the light) stays lit.
  EXPECT_EQ(cv::norm(shaded.rgb, plain.rgb, cv::NORM_INF, ~outside & floor_px), 0.0);
  EXPECT_EQ(cv::norm(shaded.rgb, plain.rgb, cv::NORM_INF, shaded.mask == 2), 0.0);
  // A region across the shadow's edge holds the whole render's pixels there.
  const cv::Rect box = cv::boundingRect(expected);
  const cv::Rect part_rect(box.x + box.width / 2, box.y, box.width / 2 + 8, box.height / 2);
  RenderedFrame part;
  renderer.Render(scene, X_WC, RenderOutputs::kRgb, &part, part_rect);
  EXPECT_EQ(cv::norm(part.rgb, shaded.rgb(part_rect), cv::NORM_INF), 0.0);
  ::testing::Test::RecordProperty("shadow_pixels", std::to_string(cv::countNonZero(got)));
}

// A box (seen on three faces), a sphere and a cylinder in front of a back wall.
Scene AnalyticScene() {
  Scene scene;
  Material m;
  scene.shapes.push_back(
      SceneShape::Box({0.15, 0.1, 0.12},
                      Pose({-0.25, 0.05, 1.3}, Rot(0.6, {1, 1, 0}) * Rot(0.4, {0, 0, 1})), m, 1));
  scene.shapes.push_back(SceneShape::Sphere(0.12, Pose({0.2, -0.1, 1.1}), m, 2));
  scene.shapes.push_back(
      SceneShape::Cylinder(0.06, 0.35, Pose({0.15, 0.2, 1.0}, Rot(1.2, {1, 0.3, 0})), m, 3));
  scene.shapes.push_back(SceneShape::Box({1.5, 1.5, 0.01}, Pose({0.0, 0.0, 2.2}), m, 4));
  return scene;
}

struct AnalyticImages {
  cv::Mat ids;     // CV_16U analytic instance id (0 = no hit)
  cv::Mat depth;   // CV_64F analytic z
  cv::Mat facing;  // CV_64F |cos| between ray and normal
};

AnalyticImages CastAll(const Scene& scene, const Intrinsics& k, const Eigen::Isometry3d& X_WC) {
  AnalyticImages a{cv::Mat(k.height, k.width, CV_16U, cv::Scalar(0)),
                   cv::Mat(k.height, k.width, CV_64F, cv::Scalar(0)),
                   cv::Mat(k.height, k.width, CV_64F, cv::Scalar(0))};
  for (int v = 0; v < k.height; ++v)
    for (int u = 0; u < k.width; ++u) {
      const auto hit = CastPixel(scene.shapes, k, X_WC, u, v);
      if (!hit) continue;
      const Eigen::Vector3d d = test::PixelRay(k, X_WC, u, v).normalized();
      a.ids.at<std::uint16_t>(v, u) = scene.shapes[hit->first].instance_id;
      a.depth.at<double>(v, u) = hit->second.t;
      a.facing.at<double>(v, u) = std::abs(d.dot(hit->second.normal_W));
    }
  return a;
}

// True if the analytic id is the same over the (2r+1)^2 neighbourhood of (u, v).
bool AwayFromEdges(const cv::Mat& ids, int u, int v, int r) {
  if (u < r || v < r || u >= ids.cols - r || v >= ids.rows - r) return false;
  const std::uint16_t id = ids.at<std::uint16_t>(v, u);
  for (int dv = -r; dv <= r; ++dv)
    for (int du = -r; du <= r; ++du)
      if (ids.at<std::uint16_t>(v + dv, u + du) != id) return false;
  return true;
}

TEST(Renderer, DepthEqualsRayCastAndMaskAgreesWithGeometry) {
  const CameraConfig camera = TestCamera(400, 300, 420.0, 425.0, 201.0, 148.0);
  const Eigen::Isometry3d X_WC = Pose({0.05, -0.02, 0.0}, Rot(0.05, {0, 1, 0}));
  const Scene scene = AnalyticScene();
  Renderer renderer(camera);
  const RenderedFrame frame = renderer.Render(scene, X_WC, RenderOutputs::kRgbDepthMask);
  const AnalyticImages truth = CastAll(scene, camera.intrinsics, X_WC);

  int checked_depth = 0, checked_mask = 0, mask_mismatches = 0;
  double worst_box = 0.0, worst_curved = 0.0;
  for (int v = 0; v < camera.intrinsics.height; ++v) {
    for (int u = 0; u < camera.intrinsics.width; ++u) {
      if (!AwayFromEdges(truth.ids, u, v, 2)) continue;
      const std::uint16_t id = truth.ids.at<std::uint16_t>(v, u);
      ++checked_mask;
      if (frame.mask.at<std::uint16_t>(v, u) != id) ++mask_mismatches;
      if (id == 0) {
        EXPECT_EQ(frame.depth.at<float>(v, u), 0.0f);
        continue;
      }
      if (truth.facing.at<double>(v, u) < 0.6) continue;  // grazing: facets matter too much
      const double error = std::abs(frame.depth.at<float>(v, u) - truth.depth.at<double>(v, u));
      ++checked_depth;
      if (id == 1 || id == 4)
        worst_box = std::max(worst_box, error);
      else
        worst_curved = std::max(worst_curved, error);
    }
  }
  EXPECT_GT(checked_depth, 50000);
  EXPECT_EQ(mask_mismatches, 0) << "of " << checked_mask << " interior pixels";
  // Planar faces are exact up to float rounding; curved ones within the facet tolerance.
  EXPECT_LT(worst_box, 1e-4);
  EXPECT_LT(worst_curved, 1e-3);
  RecordProperty("worst_box_depth_error_m", std::to_string(worst_box));
  RecordProperty("worst_curved_depth_error_m", std::to_string(worst_curved));
}

TEST(Renderer, RayCastSpheresCoverExactlyThePixelsTheirRaysHit) {
  // Overlapping spheres, on and off axis, small and large: every pixel, edges included.
  const CameraConfig camera = TestCamera(320, 240, 330.0, 320.0, 161.2, 118.9);
  const Eigen::Isometry3d X_WC = LookAt({0.2, -0.3, -0.1}, {0.0, 0.0, 1.5}, {0, -1, 0});
  Scene scene;
  scene.shapes.push_back(SceneShape::Sphere(0.25, Pose({0.0, 0.0, 1.6}), Material{}, 1));
  scene.shapes.push_back(SceneShape::Sphere(0.07, Pose({0.15, -0.1, 1.3}), Material{}, 2));
  scene.shapes.push_back(SceneShape::Sphere(0.02, Pose({-0.5, 0.3, 1.1}), Material{}, 3));
  scene.shapes.push_back(SceneShape::Sphere(0.4, Pose({0.9, 0.5, 2.5}), Material{}, 4));
  Renderer renderer(camera);
  const RenderedFrame frame = renderer.Render(scene, X_WC, RenderOutputs::kRgbDepthMask);
  EXPECT_EQ(renderer.last_triangle_count(), 8);  // two per sphere
  const AnalyticImages truth = CastAll(scene, camera.intrinsics, X_WC);
  int mismatches = 0;
  double worst_depth = 0.0;
  for (int v = 0; v < camera.intrinsics.height; ++v)
    for (int u = 0; u < camera.intrinsics.width; ++u) {
      const std::uint16_t id = truth.ids.at<std::uint16_t>(v, u);
      if (frame.mask.at<std::uint16_t>(v, u) != id) ++mismatches;
      if (id != 0 && frame.mask.at<std::uint16_t>(v, u) == id)
        worst_depth = std::max(
            worst_depth, std::abs(frame.depth.at<float>(v, u) - truth.depth.at<double>(v, u)));
    }
  // Only rays that graze a silhouette to within float rounding may disagree.
  EXPECT_LE(mismatches, 3);
  EXPECT_LT(worst_depth, 1e-4);
}

TEST(Renderer, SpheresTooNearForRayCastingAreTessellated) {
  const CameraConfig camera = TestCamera(320, 240, 300.0, 300.0, 159.5, 119.5);
  Scene scene;
  scene.shapes.push_back(SceneShape::Sphere(0.1, Pose({0.0, 0.0, 0.25}), Material{}, 1));
  Renderer renderer(camera);
  const RenderedFrame frame =
      renderer.Render(scene, Eigen::Isometry3d::Identity(), RenderOutputs::kRgbDepthMask);
  EXPECT_GT(renderer.last_triangle_count(), 2);
  EXPECT_EQ(frame.mask.at<std::uint16_t>(119, 159), 1);
  EXPECT_NEAR(frame.depth.at<float>(119, 160), 0.15, 1e-3);
}

TEST(Renderer, ColourIsTheSameInBothModesAndRgbOnlyHasNoDepth) {
  const CameraConfig camera = TestCamera(320, 240, 300.0, 300.0, 159.5, 119.5);
  const Scene scene = AnalyticScene();
  Renderer renderer(camera);
  RenderedFrame full, rgb_only;
  renderer.Render(scene, Eigen::Isometry3d::Identity(), RenderOutputs::kRgbDepthMask, &full);
  renderer.Render(scene, Eigen::Isometry3d::Identity(), RenderOutputs::kRgb, &rgb_only);
  ASSERT_EQ(full.rgb.type(), CV_8UC3);
  ASSERT_EQ(full.depth.type(), CV_32FC1);
  ASSERT_EQ(full.mask.type(), CV_16UC1);
  EXPECT_EQ(cv::norm(full.rgb, rgb_only.rgb, cv::NORM_INF), 0.0);
  EXPECT_TRUE(rgb_only.depth.empty());
  EXPECT_TRUE(rgb_only.mask.empty());
}

// A region's images are the whole render's pixels there, byte for byte, in every output, also
// for regions at the image's edges, one pixel, and the whole image; shapes outside the region's
// view are not drawn.
TEST(Renderer, RegionsAreExactlyTheWholeImagesPixels) {
  const CameraConfig camera = TestCamera(320, 240, 300.0, 300.0, 159.5, 119.5);
  Scene scene = AnalyticScene();
  SceneTag tag;
  tag.tag_id = 3;
  tag.size_m = 0.08;
  tag.X_WT = Pose({-0.05, -0.2, 1.25}, Rot(3.0, {1, 0.1, 0}));
  scene.tags.push_back(tag);
  const Eigen::Isometry3d X_WC = Pose({0.02, -0.01, 0.0}, Rot(0.05, {0, 1, 0}));
  Renderer renderer(camera);
  const RenderedFrame whole = renderer.Render(scene, X_WC, RenderOutputs::kRgbDepthMask);
  const int whole_triangles = renderer.last_triangle_count();
  EXPECT_EQ(whole.region, cv::Rect(0, 0, 320, 240));
  EXPECT_TRUE(whole.IsWhole(camera.intrinsics));
  RenderedFrame part;
  for (const cv::Rect& region :
       {cv::Rect(100, 60, 90, 70), cv::Rect(0, 0, 41, 33), cv::Rect(250, 190, 70, 50),
        cv::Rect(17, 200, 1, 1), cv::Rect(0, 0, 320, 240), cv::Rect(150, 0, 12, 240)}) {
    SCOPED_TRACE(::testing::Message() << region);
    for (RenderOutputs outputs : {RenderOutputs::kRgb, RenderOutputs::kRgbDepthMask}) {
      renderer.Render(scene, X_WC, outputs, &part, region);
      EXPECT_EQ(part.region, region);
      ASSERT_EQ(part.rgb.size(), region.size());
      EXPECT_EQ(cv::norm(part.rgb, whole.rgb(region), cv::NORM_INF), 0.0);
      if (outputs == RenderOutputs::kRgb) {
        EXPECT_TRUE(part.depth.empty());
        continue;
      }
      EXPECT_EQ(cv::norm(part.depth, whole.depth(region), cv::NORM_INF), 0.0);
      EXPECT_EQ(cv::norm(part.mask, whole.mask(region), cv::NORM_INF), 0.0);
    }
  }
  // A corner region that sees only the back plate draws fewer triangles than the whole view.
  renderer.Render(scene, X_WC, RenderOutputs::kRgbDepthMask, &part, cv::Rect(290, 0, 30, 20));
  EXPECT_LT(renderer.last_triangle_count(), whole_triangles);
  EXPECT_EQ(cv::countNonZero(part.mask == 4), 600);
  // Whole again after regions: the same image as the first render.
  EXPECT_EQ(cv::norm(renderer.Render(scene, X_WC).rgb, whole.rgb, cv::NORM_INF), 0.0);
  // Motion blur over a region is the region of the blurred image.
  const std::vector<Scene> scenes(3, scene);
  const std::vector<Eigen::Isometry3d> poses = {X_WC, Pose({0.03, 0.0, 0.0}) * X_WC,
                                                Pose({0.06, 0.0, 0.0}) * X_WC};
  RenderedFrame blurred, blurred_part;
  renderer.RenderExposure(scenes, poses, RenderOutputs::kRgbDepthMask, &blurred);
  const cv::Rect region(60, 40, 120, 100);
  renderer.RenderExposure(scenes, poses, RenderOutputs::kRgbDepthMask, &blurred_part, region);
  EXPECT_EQ(cv::norm(blurred_part.rgb, blurred.rgb(region), cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(blurred_part.mask, blurred.mask(region), cv::NORM_INF), 0.0);
}

TEST(Renderer, ImpossibleRegionsFailClearly) {
  const CameraConfig camera = TestCamera(160, 120, 150.0, 150.0, 79.5, 59.5);
  Renderer renderer(camera);
  RenderedFrame frame;
  const Scene scene = AnalyticScene();
  for (const cv::Rect& region : {cv::Rect(0, 0, 0, 10), cv::Rect(-1, 0, 10, 10),
                                 cv::Rect(150, 100, 11, 10), cv::Rect(0, 0, 161, 120)}) {
    try {
      renderer.Render(scene, Eigen::Isometry3d::Identity(), RenderOutputs::kRgb, &frame, region);
      ADD_FAILURE() << "no error for " << region;
    } catch (const vfg::Error& e) {
      EXPECT_NE(std::string(e.what()).find("not inside the 160x120 image"), std::string::npos)
          << e.what();
    }
  }
  CameraConfig distorted = camera;
  distorted.distortion.k1 = -0.1;
  Renderer with_distortion(distorted);
  try {
    with_distortion.Render(scene, Eigen::Isometry3d::Identity(), RenderOutputs::kRgb, &frame,
                           cv::Rect(10, 10, 20, 20));
    ADD_FAILURE() << "no error for a region with distortion";
  } catch (const vfg::Error& e) {
    EXPECT_NE(std::string(e.what()).find("lens distortion"), std::string::npos) << e.what();
  }
  // Without a region the distorted camera still renders the whole image.
  with_distortion.Render(scene, Eigen::Isometry3d::Identity(), RenderOutputs::kRgb, &frame);
  EXPECT_TRUE(frame.IsWhole(distorted.intrinsics));
}

TEST(Renderer, ShapesPartlyInViewAreDrawnAndHiddenOnesAreCulled) {
  const CameraConfig camera = TestCamera(320, 240, 300.0, 300.0, 159.5, 119.5);
  Scene scene;
  // Centre far left of the view, but the box reaches into it.
  scene.shapes.push_back(SceneShape::Box({1.0, 0.1, 0.1}, Pose({-1.6, 0.0, 2.0}), Material{}, 1));
  // Behind the camera.
  scene.shapes.push_back(SceneShape::Sphere(0.2, Pose({0.0, 0.0, -1.0}), Material{}, 2));
  Renderer renderer(camera);
  const RenderedFrame frame =
      renderer.Render(scene, Eigen::Isometry3d::Identity(), RenderOutputs::kRgbDepthMask);
  EXPECT_GT(cv::countNonZero(frame.mask == 1), 100);
  EXPECT_EQ(cv::countNonZero(frame.mask == 2), 0);
  EXPECT_EQ(renderer.last_triangle_count(), 12);
}

TEST(Renderer, MeshesAreUploadedOnceAndForgottenWhenDropped) {
  const CameraConfig camera = TestCamera(160, 120, 150.0, 150.0, 79.5, 59.5);
  Renderer renderer(camera);
  auto mesh = std::make_shared<const Mesh>(UnitBoxMesh());
  RenderedFrame frame;
  for (int i = 0; i < 3; ++i) {
    // A scene rebuilt every frame that shares the mesh.
    Scene scene;
    scene.shapes.push_back(SceneShape::MeshShape(mesh, Pose({0.01 * i, 0.0, 2.0}), Material{}, 7));
    renderer.Render(scene, Eigen::Isometry3d::Identity(), RenderOutputs::kRgbDepthMask, &frame);
    EXPECT_EQ(renderer.cached_mesh_count(), 1);
    EXPECT_GT(cv::countNonZero(frame.mask == 7), 100);
  }
  // Another mesh replaces it; the old one is forgotten once nobody holds it.
  mesh = std::make_shared<const Mesh>(UnitSphereMesh(16, 8));
  Scene scene;
  scene.shapes.push_back(SceneShape::MeshShape(mesh, Pose({0.0, 0.0, 2.0}), Material{}, 8));
  renderer.Render(scene, Eigen::Isometry3d::Identity(), RenderOutputs::kRgbDepthMask, &frame);
  EXPECT_EQ(renderer.cached_mesh_count(), 1);
  EXPECT_GT(cv::countNonZero(frame.mask == 8), 100);
  EXPECT_EQ(cv::countNonZero(frame.mask == 7), 0);
}

TEST(Renderer, MotionBlurAveragesSubframes) {
  const CameraConfig camera = TestCamera(200, 100, 200.0, 200.0, 99.5, 49.5);
  // A white sphere sweeping right over 4 sub-frames.
  std::vector<Scene> scenes(4);
  std::vector<Eigen::Isometry3d> poses(4, Eigen::Isometry3d::Identity());
  for (int i = 0; i < 4; ++i) {
    scenes[i].background_rgb.setZero();
    scenes[i].shapes.push_back(
        SceneShape::Sphere(0.05, Pose({-0.2 + 0.1 * i, 0.0, 1.0}), Flat({1.0f, 1.0f, 1.0f}), 1));
  }
  Renderer renderer(camera);
  RenderedFrame blurred;
  renderer.RenderExposure(scenes, poses, RenderOutputs::kRgbDepthMask, &blurred);
  // Mean of the individual renders, to within rounding.
  cv::Mat sum(100, 200, CV_32FC3, cv::Scalar::all(0));
  for (int i = 0; i < 4; ++i) cv::accumulate(renderer.Render(scenes[i], poses[i]).rgb, sum);
  cv::Mat mean;
  sum.convertTo(mean, CV_8U, 0.25);
  EXPECT_LE(cv::norm(blurred.rgb, mean, cv::NORM_INF), 1.0);
  // Quarter-bright blobs along the path; the mask comes from the middle sub-frame (i = 2, at
  // u = 99.5).
  EXPECT_EQ(blurred.rgb.at<cv::Vec3b>(49, 80)[1], 64);
  EXPECT_EQ(blurred.mask.at<std::uint16_t>(49, 100), 1);
  EXPECT_EQ(blurred.mask.at<std::uint16_t>(49, 80), 0);
  EXPECT_EQ(blurred.mask.at<std::uint16_t>(49, 119), 0);
  // One sub-frame is a plain render.
  RenderedFrame single;
  renderer.RenderExposure(std::span(scenes).first(1), std::span(poses).first(1),
                          RenderOutputs::kRgb, &single);
  EXPECT_EQ(cv::norm(single.rgb, renderer.Render(scenes[0], poses[0]).rgb, cv::NORM_INF), 0.0);
  // Mismatched spans are an error.
  EXPECT_THROW(
      renderer.RenderExposure(scenes, std::span(poses).first(3), RenderOutputs::kRgb, &single),
      vfg::Error);
}

TEST(Renderer, ExposureSubframeTimesSpanTheExposure) {
  EXPECT_EQ(ExposureSubframeTimes(1000, 0, 1), std::vector<TimeUs>({1000}));
  EXPECT_EQ(ExposureSubframeTimes(1000, 4000, 4), std::vector<TimeUs>({1500, 2500, 3500, 4500}));
  EXPECT_THROW(ExposureSubframeTimes(0, 1000, 0), vfg::Error);
}

// Asserts that `f` throws vfg::Error whose message contains `needle`.
template <typename F>
void ExpectErrorMentioning(F f, const std::string& needle) {
  try {
    f();
    ADD_FAILURE() << "no error; expected one mentioning '" << needle << "'";
  } catch (const vfg::Error& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(Renderer, ImpossibleRequestsFailClearly) {
  const CameraConfig camera = TestCamera(160, 120, 150.0, 150.0, 79.5, 59.5);
  // No OSMesa context for an OpenGL version that does not exist.
  RendererOptions future;
  future.gl_major = 9;
  future.gl_minor = 9;
  ExpectErrorMentioning([&] { Renderer r(camera, future); }, "OSMesa could not create");
  // Larger than the camera's field list allows (8192 px, below llvmpipe's framebuffer limit; the
  // renderer's own check against the OpenGL limit stays for drivers with a smaller one).
  ExpectErrorMentioning([&] { Renderer r(TestCamera(40000, 16, 100, 100, 10, 8)); },
                        "intrinsics.width = 40000: must be in [16, 8192]");
  // Nonsense cameras and options.
  CameraConfig bad = camera;
  bad.clip.far_m = bad.clip.near_m;
  ExpectErrorMentioning([&] { Renderer r(bad); }, "clip.far must be greater than 'near'");
  RendererOptions no_tolerance;
  no_tolerance.max_facet_error_px = 0.0;
  ExpectErrorMentioning([&] { Renderer r(camera, no_tolerance); }, "max_facet_error_px");
  // Mesa reads LP_NUM_THREADS once per process: a different count later is refused.
  Renderer first(camera);
  RendererOptions other_threads;
  other_threads.lp_num_threads = RendererOptions{}.lp_num_threads + 1;
  ExpectErrorMentioning([&] { Renderer r(camera, other_threads); }, "LP_NUM_THREADS");
  // Invalid scenes and poses.
  Scene scene;
  scene.shapes.push_back(SceneShape::Sphere(-0.1, Pose({0, 0, 1}), Material{}, 1));
  ExpectErrorMentioning([&] { first.Render(scene, Eigen::Isometry3d::Identity()); }, "shape 0");
  scene.shapes[0].radius_m = 0.1;
  scene.tags.push_back(SceneTag{});
  scene.tags[0].tag_id = 5000;
  ExpectErrorMentioning([&] { first.Render(scene, Eigen::Isometry3d::Identity()); }, "tag36h11");
  scene.tags.clear();
  Eigen::Isometry3d broken = Eigen::Isometry3d::Identity();
  broken(0, 0) = std::nan("");
  ExpectErrorMentioning([&] { first.Render(scene, broken); }, "X_WC");
  // A moved-from renderer says so.
  Renderer moved = std::move(first);
  ExpectErrorMentioning([&] { first.Render(scene, Eigen::Isometry3d::Identity()); }, "moved from");
  EXPECT_NO_THROW(moved.Render(scene, Eigen::Isometry3d::Identity()));
}

// Issue 24: a tag seen 89.75 deg from frontal (its plane 4 mm from the camera centre, its image a
// 38 px sliver 2.9 px from the plane's vanishing line) sent llvmpipe's anisotropic sampler into a
// loop of ~2e10 texel reads; this is the draw that hung in the dataset (episode 1, frame 105),
// pose for pose. Edge-on tags are now sampled trilinearly: the render returns, the sliver is
// there, and it is exactly what a renderer without anisotropic filtering draws. An oblique tag
// that is not edge-on keeps the anisotropic filter.
TEST(Renderer, EdgeOnTagsRenderWithoutTheAnisotropicLoop) {
  CameraConfig camera = TestCamera(640, 480, 700.0, 700.0, 319.5, 239.5);
  camera.clip.far_m = 10.0;
  Eigen::Isometry3d X_CT = Eigen::Isometry3d::Identity();
  X_CT.matrix().topRows<3>() << -0.17410996161540052, 0.033592839975612951, 0.98415305840537648,
      -0.12527656547084406, -0.84630420850541621, -0.51605887807081219, -0.13210761155329309,
      -0.13411729922248639, 0.50344305331616712, -0.85589412631859285, 0.11828075329920601,
      0.92671022189058094;
  Scene scene;
  scene.tags.push_back(SceneTag{});
  scene.tags[0].tag_id = 2;
  scene.tags[0].size_m = 0.1;
  scene.tags[0].X_WT = X_CT;
  Renderer anisotropic(camera);
  RendererOptions no_anisotropy;
  no_anisotropy.tag_max_anisotropy = 1.0f;
  Renderer trilinear(camera, no_anisotropy);
  const auto render = [&](Renderer& r) {
    return r.Render(scene, Eigen::Isometry3d::Identity(), RenderOutputs::kRgbDepthMask);
  };
  const RenderedFrame edge_on = render(anisotropic);  // never returned before
  const RenderedFrame edge_on_trilinear = render(trilinear);
  EXPECT_GE(cv::countNonZero(edge_on.mask), 30);
  EXPECT_EQ(cv::norm(edge_on.rgb, edge_on_trilinear.rgb, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(edge_on.depth, edge_on_trilinear.depth, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(edge_on.mask, edge_on_trilinear.mask, cv::NORM_INF), 0.0);

  scene.tags[0].X_WT = Pose({0.0, 0.0, 0.6}, Rot(75.0 * M_PI / 180.0, Eigen::Vector3d::UnitY()));
  const RenderedFrame oblique = render(anisotropic), oblique_trilinear = render(trilinear);
  EXPECT_GE(cv::countNonZero(oblique.mask), 1000);
  EXPECT_GT(cv::norm(oblique.rgb, oblique_trilinear.rgb, cv::NORM_L1), 0.0);
}

}  // namespace
}  // namespace vfg::cam
