// The OpenCV forms of the camera model project as the camera model says.

#include "camera/opencv_camera.h"

#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>

namespace vfg::cam {
namespace {

TEST(OpenCvCamera, ProjectsLikeThePinholeModelWithDistortion) {
  Intrinsics k;
  k.fx = 610, k.fy = 590, k.cx = 320.5, k.cy = 241.25;
  Distortion d;
  d.k1 = -0.2, d.k2 = 0.05, d.p1 = 0.001, d.p2 = -0.002, d.k3 = 0.01;
  const std::vector<cv::Point3d> p = {{0.1, -0.05, 0.8}};
  std::vector<cv::Point2d> uv;
  cv::projectPoints(p, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), CameraMatrix(k), DistortionVector(d),
                    uv);
  // OpenCV's radial-tangential model written out.
  const double x = 0.1 / 0.8, y = -0.05 / 0.8, r2 = x * x + y * y;
  const double radial = 1 + d.k1 * r2 + d.k2 * r2 * r2 + d.k3 * r2 * r2 * r2;
  const double xd = x * radial + 2 * d.p1 * x * y + d.p2 * (r2 + 2 * x * x);
  const double yd = y * radial + d.p1 * (r2 + 2 * y * y) + 2 * d.p2 * x * y;
  EXPECT_NEAR(uv[0].x, k.fx * xd + k.cx, 1e-9);
  EXPECT_NEAR(uv[0].y, k.fy * yd + k.cy, 1e-9);
  const Eigen::Matrix3d K = k.K();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) EXPECT_EQ(CameraMatrix(k).at<double>(r, c), K(r, c));
}

}  // namespace
}  // namespace vfg::cam
