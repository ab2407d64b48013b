// The test-only generator must itself be exact: pixel convention, antialiasing and distortion.
#include "synthetic_scene.h"

#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>

#include "camera/opencv_camera.h"
#include "vision_test_support.h"

namespace vfg::cam::testing {
namespace {

// A large grey card facing the camera whose left edge projects onto the column u = x_edge.
SyntheticScene CardWithEdgeAt(const CameraConfig& cam, double u_edge, double depth) {
  SyntheticScene scene;
  scene.background = 40.0;
  SyntheticQuad q;
  q.X_CQ = Eigen::Isometry3d::Identity();
  q.X_CQ.translation() = Eigen::Vector3d(0, 0, depth);
  const double x_edge = (u_edge - cam.intrinsics.cx) / cam.intrinsics.fx * depth;
  q.x_range = {x_edge, x_edge + 1.0};
  q.y_range = {-1.0, 1.0};
  q.grey = 200.0;
  scene.quads.push_back(q);
  return scene;
}

TEST(SyntheticScene, PixelCentresAreAtIntegersAndEdgesAreBoxFiltered) {
  const CameraConfig cam = DefaultCamera();
  const SyntheticCamera sc(cam, 8);
  // Edge through the centres of column 300: that column is half covered, its neighbours not.
  const cv::Mat a = sc.Render(CardWithEdgeAt(cam, 300.0, 1.0));
  EXPECT_NEAR(a.at<uchar>(240, 300), 120.0, 1.0);
  EXPECT_EQ(a.at<uchar>(240, 299), 40);
  EXPECT_EQ(a.at<uchar>(240, 301), 200);
  // A quarter pixel further right covers a quarter of column 300.
  const cv::Mat b = sc.Render(CardWithEdgeAt(cam, 300.25, 1.0));
  EXPECT_NEAR(b.at<uchar>(240, 300), 40.0 + 0.25 * 160.0, 1.0);
}

TEST(SyntheticScene, DistortedRaysReprojectToTheirPixels) {
  const CameraConfig cam = DistortedCamera();
  const SyntheticCamera sc(cam, 4);
  // Points on the rays of a few pixels (ray through pixel centre = undistortion of that centre)
  // must project back onto the pixel with OpenCV's own model.
  for (const cv::Point2d px : {cv::Point2d(0, 0), cv::Point2d(639, 479), cv::Point2d(320, 10),
                               cv::Point2d(5, 400), cv::Point2d(319.5, 239.5)}) {
    std::vector<cv::Point2d> in{px}, ideal;
    const cv::Mat K = (cv::Mat_<double>(3, 3) << 600, 0, 319.5, 0, 600, 239.5, 0, 0, 1);
    const cv::Mat D = DistortionVector(cam.distortion);
    cv::undistortPoints(in, ideal, K, D, cv::noArray(), cv::noArray(),
                        cv::TermCriteria(cv::TermCriteria::COUNT, 40, 0.0));
    const cv::Point2d back = sc.Project(Eigen::Vector3d(ideal[0].x, ideal[0].y, 1.0) * 0.7);
    EXPECT_NEAR(back.x, px.x, 1e-6);
    EXPECT_NEAR(back.y, px.y, 1e-6);
  }
  // A rendered straight edge follows the distorted curve: the half-covered pixel of the row
  // through the principal point sits where the model puts the edge.
  const SyntheticScene scene = CardWithEdgeAt(DefaultCamera(), 100.0, 1.0);
  const cv::Mat img = sc.Render(scene);
  const cv::Point2d edge = sc.Project(Eigen::Vector3d((100.0 - 319.5) / 600.0, 0.0, 1.0));
  const int col = static_cast<int>(std::lround(edge.x));
  const double covered = (img.at<uchar>(240, col) - 40.0) / 160.0;  // fraction of 200 grey
  EXPECT_NEAR(col + 0.5 - covered, edge.x, 0.08);
}

}  // namespace
}  // namespace vfg::cam::testing
