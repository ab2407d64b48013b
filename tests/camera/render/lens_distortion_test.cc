#include "camera/render/lens_distortion.h"

#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>

namespace vfg::cam {
namespace {

const Distortion kBarrel{-0.28, 0.09, 0.0012, -0.0008, -0.01};

TEST(LensDistortion, MatchesOpenCvAndInvertsIt) {
  const cv::Matx33d K = cv::Matx33d::eye();
  const Eigen::Matrix<double, 5, 1> d = kBarrel.Coefficients();
  const std::vector<double> D(d.data(), d.data() + 5);
  for (double x : {-0.6, -0.2, 0.0, 0.35, 0.55})
    for (double y : {-0.45, 0.0, 0.1, 0.4}) {
      std::vector<cv::Point2d> image;
      cv::projectPoints(std::vector<cv::Point3d>{{x, y, 1.0}}, cv::Vec3d(0, 0, 0),
                        cv::Vec3d(0, 0, 0), K, D, image);
      const Eigen::Vector2d ours = DistortNormalized(kBarrel, {x, y});
      EXPECT_NEAR(ours.x(), image[0].x, 1e-12);
      EXPECT_NEAR(ours.y(), image[0].y, 1e-12);
      const std::optional<Eigen::Vector2d> back = UndistortNormalized(kBarrel, ours);
      ASSERT_TRUE(back);
      EXPECT_NEAR(back->x(), x, 1e-10);
      EXPECT_NEAR(back->y(), y, 1e-10);
    }
  // Beyond the fold of the radial model (r (1 + k1 r^2) peaks at r = 1 / sqrt(3 |k1|)) there is
  // no valid ray.
  EXPECT_FALSE(UndistortNormalized(Distortion{-0.5, 0, 0, 0, 0}, {0.9, 0.0}));
}

TEST(LensDistortion, RemapSamplesAlongTheDistortedRays) {
  Intrinsics k;
  k.width = 320;
  k.height = 240;
  k.fx = 300.0;
  k.fy = 290.0;
  k.cx = 161.0;
  k.cy = 118.0;
  const LensDistortionRemap remap(k, kBarrel, 2000);
  const Intrinsics& r = remap.render_intrinsics();
  EXPECT_EQ(remap.invalid_pixel_count(), 0);
  // Barrel distortion needs a wider pinhole render than the output.
  EXPECT_GT(r.width, k.width);
  EXPECT_GT(r.height, k.height);
  // A pinhole image whose pixels encode their own coordinates: the remapped value at each output
  // pixel must be the render pixel of the undistorted ray of that pixel.
  cv::Mat coords(r.height, r.width, CV_32FC2);
  for (int v = 0; v < r.height; ++v)
    for (int u = 0; u < r.width; ++u) coords.at<cv::Vec2f>(v, u) = cv::Vec2f(u, v);
  cv::Mat sampled;
  remap.RemapLinear(coords, &sampled);
  double worst = 0.0;
  for (int v = 0; v < k.height; v += 7)
    for (int u = 0; u < k.width; u += 5) {
      const cv::Vec2f s = sampled.at<cv::Vec2f>(v, u);
      const Eigen::Vector2d ray((s[0] - r.cx) / r.fx, (s[1] - r.cy) / r.fy);
      const Eigen::Vector2d xy = DistortNormalized(kBarrel, ray);
      worst = std::max(worst, std::hypot(k.fx * xy.x() + k.cx - u, k.fy * xy.y() + k.cy - v));
    }
  // Fixed-point remap tables resolve 1/32 px.
  EXPECT_LT(worst, 0.05);
  // Nearest-neighbour: the value of an existing render pixel within half a pixel of the ray.
  cv::Mat ids(r.height, r.width, CV_16UC1);
  for (int v = 0; v < r.height; ++v)
    for (int u = 0; u < r.width; ++u) ids.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>(u);
  cv::Mat nearest;
  remap.RemapNearest(ids, &nearest);
  EXPECT_EQ(nearest.type(), CV_16UC1);
  for (int v = 0; v < k.height; v += 11)
    for (int u = 0; u < k.width; u += 13)
      EXPECT_NEAR(nearest.at<std::uint16_t>(v, u), sampled.at<cv::Vec2f>(v, u)[0], 0.55);
}

}  // namespace
}  // namespace vfg::cam
