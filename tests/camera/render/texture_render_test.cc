// Diffuse maps: each texel lands where cv::projectPoints puts its point of the surface, with the
// colour of the texel times the surface's shading (the same surface untextured and white gives
// the shading); tags stay on top; maps are sampled as tags are (mipmapped, anisotropic, trilinear
// on surfaces seen edge-on).

#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "camera/render/renderer.h"
#include "camera/render/texture.h"
#include "render_test_support.h"

namespace vfg::cam {
namespace {

using test::Pose;
using test::Rot;
using test::TestCamera;

// A unit square in z = 0 facing -z (toward a camera in front of it), texture upright as seen
// from there: u along x, v up the image (v = 1/2 - y, the camera's y pointing down).
std::shared_ptr<const Mesh> TexturedSquare() {
  Mesh m;
  m.positions = {
      {-0.5f, -0.5f, 0.0f}, {-0.5f, 0.5f, 0.0f}, {0.5f, 0.5f, 0.0f}, {0.5f, -0.5f, 0.0f}};
  m.normals.assign(4, Eigen::Vector3f(0.0f, 0.0f, -1.0f));
  m.indices = {0, 1, 2, 0, 2, 3};
  for (const Eigen::Vector3f& p : m.positions) m.uvs.emplace_back(p.x() + 0.5f, 0.5f - p.y());
  return std::make_shared<const Mesh>(m);
}

// A 64 x 64 image of four quadrants of distinct colours (B, G, R).
cv::Mat Quadrants() {
  cv::Mat img(64, 64, CV_8UC3);
  img(cv::Rect(0, 0, 32, 32)).setTo(cv::Scalar(30, 60, 220));   // top left
  img(cv::Rect(32, 0, 32, 32)).setTo(cv::Scalar(40, 200, 90));  // top right
  img(cv::Rect(0, 32, 32, 32)).setTo(cv::Scalar(210, 80, 20));  // bottom left
  img(cv::Rect(32, 32, 32, 32)).setTo(cv::Scalar(128, 128, 250));
  return img;
}

SceneShape Square(double edge, const Eigen::Isometry3d& X_WS, const Material& m,
                  std::shared_ptr<const Texture> map) {
  SceneShape s = SceneShape::MeshShape(TexturedSquare(), X_WS, m, 1);
  s.mesh_scale = Eigen::Vector3d(edge, edge, 1.0);
  s.diffuse_map = std::move(map);
  return s;
}

// Pixel of each point (shape frame) of `shape` seen by `camera` from the identity pose.
std::vector<cv::Point2d> Project(const CameraConfig& camera, const SceneShape& shape,
                                 const std::vector<Eigen::Vector3d>& points_S) {
  std::vector<cv::Point3d> p_C;
  for (const Eigen::Vector3d& p : points_S) {
    const Eigen::Vector3d c = shape.X_WS * p.cwiseProduct(shape.mesh_scale);
    p_C.emplace_back(c.x(), c.y(), c.z());
  }
  const Intrinsics& k = camera.intrinsics;
  const cv::Matx33d K(k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1);
  std::vector<cv::Point2d> px;
  cv::projectPoints(p_C, cv::Vec3d::all(0), cv::Vec3d::all(0), K, cv::noArray(), px);
  return px;
}

// Renders `shape` alone, textured with `map` and (for the shading) untextured in white.
std::pair<cv::Mat, cv::Mat> RenderBoth(Renderer& r, SceneShape shape,
                                       const std::shared_ptr<const Texture>& map) {
  Scene scene;
  shape.diffuse_map = map;
  scene.shapes = {shape};
  const cv::Mat textured = r.Render(scene, Eigen::Isometry3d::Identity(), RenderOutputs::kRgb).rgb;
  scene.shapes[0].diffuse_map = nullptr;
  scene.shapes[0].material.rgb = Eigen::Vector3f::Ones();
  return {textured, r.Render(scene, Eigen::Isometry3d::Identity(), RenderOutputs::kRgb).rgb};
}

// At each quadrant's centre: the rendered colour is the texel's times the white surface's shade.
void ExpectQuadrantColours(const CameraConfig& camera, const SceneShape& shape,
                           const cv::Mat& textured, const cv::Mat& white, double tolerance) {
  const cv::Mat img = Quadrants();
  std::vector<Eigen::Vector3d> centres;
  std::vector<cv::Vec3b> texels;
  for (double u : {0.25, 0.75})
    for (double v : {0.25, 0.75}) {
      centres.emplace_back(u - 0.5, 0.5 - v, 0.0);
      texels.push_back(
          img.at<cv::Vec3b>(static_cast<int>((1.0 - v) * 64), static_cast<int>(u * 64)));
    }
  const std::vector<cv::Point2d> px = Project(camera, shape, centres);
  for (std::size_t i = 0; i < px.size(); ++i) {
    const cv::Point p(static_cast<int>(std::lround(px[i].x)),
                      static_cast<int>(std::lround(px[i].y)));
    const cv::Vec3b got = textured.at<cv::Vec3b>(p), shade = white.at<cv::Vec3b>(p);
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(got[c], texels[i][c] * shade[c] / 255.0, tolerance)
          << "quadrant " << i << " channel " << c << " at " << p;
  }
}

TEST(DiffuseMap, EachTexelLandsWhereProjectPointsPutsItsPoint) {
  const CameraConfig camera = TestCamera(320, 240, 300.0, 300.0, 159.5, 119.5);
  Renderer r(camera);
  const auto map = MakeTexture(Quadrants(), "quadrants");
  // Unlit (exactly the texel), lit frontal, and lit at 55 degrees (mipmapped, anisotropic).
  const Material lit{Eigen::Vector3f::Ones(), 0.3f, 0.7f, 0.0f, 8.0f};
  for (const auto& [material, X_WS] :
       {std::pair{test::Flat(Eigen::Vector3f::Ones()), Pose({0.01, -0.005, 0.5})},
        std::pair{lit, Pose({0.0, 0.0, 0.5}, Rot(0.2, Eigen::Vector3d::UnitZ()))},
        std::pair{lit,
                  Pose({0.02, 0.01, 0.6}, Rot(55.0 * M_PI / 180.0, Eigen::Vector3d(1, 1, 0)))}}) {
    const SceneShape shape = Square(0.2, X_WS, material, nullptr);
    const auto [textured, white] = RenderBoth(r, shape, map);
    ExpectQuadrantColours(camera, shape, textured, white, 1.5);
  }
}

TEST(DiffuseMap, AMaterialColourMultipliesTheMap) {
  const CameraConfig camera = TestCamera(160, 120, 150.0, 150.0, 79.5, 59.5);
  Renderer r(camera);
  const auto map = MakeTexture(Quadrants(), "quadrants");
  const Material tinted{Eigen::Vector3f(0.5f, 1.0f, 0.25f), 1.0f, 0.0f, 0.0f, 1.0f};
  const SceneShape shape = Square(0.2, Pose({0.0, 0.0, 0.5}), tinted, nullptr);
  Scene scene;
  scene.shapes = {shape};
  scene.shapes[0].diffuse_map = map;
  const cv::Mat got = r.Render(scene, Eigen::Isometry3d::Identity(), RenderOutputs::kRgb).rgb;
  const cv::Point2d p = Project(camera, shape, {{-0.25, 0.25, 0.0}})[0];  // bottom-left quadrant
  const cv::Vec3b texel(210, 80, 20), px = got.at<cv::Vec3b>(cv::Point(p));
  EXPECT_NEAR(px[0], texel[0] * 0.25, 1.0);  // blue
  EXPECT_NEAR(px[1], texel[1] * 1.0, 1.0);   // green
  EXPECT_NEAR(px[2], texel[2] * 0.5, 1.0);   // red
}

TEST(DiffuseMap, TagsStayOnTopOfTheMap) {
  // The tag's pixels are the same on a textured square as on a plain one.
  const CameraConfig camera = TestCamera(320, 240, 400.0, 400.0, 159.5, 119.5);
  Renderer r(camera);
  Scene scene;
  scene.shapes = {Square(0.2, Pose({0.0, 0.0, 0.5}), Material{}, MakeTexture(Quadrants(), "q"))};
  SceneTag tag;
  tag.tag_id = 3;
  tag.size_m = 0.08;
  tag.X_WT = Pose({0.0, 0.0, 0.5});
  scene.tags = {tag};
  const RenderedFrame on_map =
      r.Render(scene, Eigen::Isometry3d::Identity(), RenderOutputs::kRgbDepthMask);
  scene.shapes[0].diffuse_map = nullptr;
  const RenderedFrame plain = r.Render(scene, Eigen::Isometry3d::Identity(), RenderOutputs::kRgb);
  // The tag square with its quiet zone: 0.1 m at 0.5 m, 80 px; 2 px inside its edge.
  const cv::Rect inside(159 - 38, 119 - 38, 78, 78);
  EXPECT_EQ(cv::norm(on_map.rgb(inside), plain.rgb(inside), cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(on_map.rgb, plain.rgb, cv::NORM_INF), 0.0);  // the map shows around it
}

TEST(DiffuseMap, RegionsHoldTheWholeImagesPixels) {
  const CameraConfig camera = TestCamera(320, 240, 300.0, 300.0, 159.5, 119.5);
  Renderer r(camera);
  Scene scene;
  scene.shapes = {Square(0.2, Pose({0.0, 0.0, 0.5}, Rot(0.6, Eigen::Vector3d::UnitY())), Material{},
                         MakeTexture(Quadrants(), "q"))};
  const RenderedFrame whole =
      r.Render(scene, Eigen::Isometry3d::Identity(), RenderOutputs::kRgbDepthMask);
  const cv::Rect region(100, 70, 64, 48);
  RenderedFrame part;
  r.Render(scene, Eigen::Isometry3d::Identity(), RenderOutputs::kRgbDepthMask, &part, region);
  EXPECT_EQ(cv::norm(part.rgb, whole.rgb(region), cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(part.mask, whole.mask(region), cv::NORM_INF), 0.0);
}

TEST(DiffuseMap, EdgeOnSurfacesAreFilteredTrilinearlyAsTagsAre) {
  // The tag pose that hung the anisotropic sampler (renderer_test.cc), as a textured square of
  // the tag's size: drawn at all, and exactly as without anisotropy; obliquely, anisotropy shows.
  CameraConfig camera = TestCamera(640, 480, 700.0, 700.0, 319.5, 239.5);
  camera.clip.far_m = 10.0;
  Eigen::Isometry3d X_CT = Eigen::Isometry3d::Identity();
  X_CT.matrix().topRows<3>() << -0.17410996161540052, 0.033592839975612951, 0.98415305840537648,
      -0.12527656547084406, -0.84630420850541621, -0.51605887807081219, -0.13210761155329309,
      -0.13411729922248639, 0.50344305331616712, -0.85589412631859285, 0.11828075329920601,
      0.92671022189058094;
  cv::Mat checker(256, 256, CV_8UC3);
  for (int y = 0; y < 256; ++y)
    for (int x = 0; x < 256; ++x)
      checker.at<cv::Vec3b>(y, x) =
          ((x / 8 + y / 8) % 2) ? cv::Vec3b(240, 240, 240) : cv::Vec3b(10, 10, 10);
  Scene scene;
  scene.shapes = {Square(0.125, X_CT, Material{}, MakeTexture(checker, "checker"))};
  Renderer anisotropic(camera);
  RendererOptions no_anisotropy;
  no_anisotropy.tag_max_anisotropy = 1.0f;
  Renderer trilinear(camera, no_anisotropy);
  const auto render = [&](Renderer& r) {
    return r.Render(scene, Eigen::Isometry3d::Identity(), RenderOutputs::kRgbDepthMask);
  };
  const RenderedFrame edge_on = render(anisotropic), edge_on_trilinear = render(trilinear);
  EXPECT_GE(cv::countNonZero(edge_on.mask), 30);
  EXPECT_EQ(cv::norm(edge_on.rgb, edge_on_trilinear.rgb, cv::NORM_INF), 0.0);
  scene.shapes[0].X_WS = Pose({0.0, 0.0, 0.6}, Rot(75.0 * M_PI / 180.0, Eigen::Vector3d::UnitY()));
  const RenderedFrame oblique = render(anisotropic), oblique_trilinear = render(trilinear);
  EXPECT_GE(cv::countNonZero(oblique.mask), 1000);
  EXPECT_GT(cv::norm(oblique.rgb, oblique_trilinear.rgb, cv::NORM_L1), 0.0);
}

TEST(DiffuseMap, BadMapsAreClearErrors) {
  Scene scene;
  scene.shapes = {SceneShape::Box(Eigen::Vector3d::Constant(0.1), Pose({0, 0, 1}), Material{}, 1)};
  scene.shapes[0].diffuse_map = MakeTexture(Quadrants(), "q");
  EXPECT_THROW(scene.Validate(), vfg::Error);  // a box has no texture coordinates
  EXPECT_THROW(MakeTexture(cv::Mat(4, 4, CV_8UC1), "grey"), vfg::Error);
  EXPECT_THROW(MakeTexture(cv::Mat(), "empty"), vfg::Error);
  try {
    LoadTexture("/nonexistent/t.png");
    ADD_FAILURE() << "no error";
  } catch (const vfg::Error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("/nonexistent/t.png: cannot be read as an image", 0), 0u)
        << e.what();
  }
}

}  // namespace
}  // namespace vfg::cam
