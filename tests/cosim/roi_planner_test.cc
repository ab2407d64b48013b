// The region of interest's planner against an independent projection (cv::projectPoints of the
// tags' corners at the object's true pose) and its whole-image rules.

#include "cosim/roi_planner.h"

#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>

#include "camera/tag_family.h"
#include "support/paper_fixture.h"

namespace vfg::cosim {
namespace {

Eigen::Isometry3d Pose(const Eigen::Vector3d& p, const Eigen::Matrix3d& R) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R;
  X.translation() = p;
  return X;
}

Eigen::Matrix3d Rot(double angle, const Eigen::Vector3d& axis) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

class RoiPlannerTest : public ::testing::Test {
 protected:
  RoiPlannerTest()
      : camera_(cam::LoadCameraConfig(testing::SourceRoot() / "assets/cameras/default.yaml")),
        tags_(cam::LoadTagLayout(testing::SourceRoot() / "assets/prism_tags.yaml")) {
    // The camera looks along +z of the world from the origin; the prism 1 m ahead, turned so
    // that several tags face the camera.
    X_WC_ = Eigen::Isometry3d::Identity();
    X_WO_ = Pose({0.02, -0.01, 1.0}, Rot(2.4, {1, 0.4, 0.2}));
    // Three fingertips around the object.
    for (const Eigen::Vector3d& p_O :
         {Eigen::Vector3d(0.03, 0.0, 0.0), Eigen::Vector3d(-0.02, 0.03, 0.01),
          Eigen::Vector3d(-0.02, -0.03, -0.01)})
      X_WT_.push_back(X_WO_ * Pose(p_O, Eigen::Matrix3d::Identity()));
  }

  // The white borders' corners of the tags facing the camera at X_WO, by cv::projectPoints.
  std::vector<cv::Point2d> ProjectedCorners(const Eigen::Isometry3d& X_WO) const {
    const Eigen::Isometry3d X_CO = X_WC_.inverse() * X_WO;
    std::vector<cv::Point3d> points;
    for (const cam::TagPlacement& t : tags_.tags) {
      const Eigen::Vector3d front_C = -(X_CO * t.X_OT).linear().col(2);
      const Eigen::Vector3d centre_C = X_CO * t.X_OT.translation();
      if (front_C.dot(-centre_C) <= 0.0) continue;
      const double half = 0.5 * t.size_m * cam::TagTotalWidthCells() / cam::TagBlackWidthCells();
      for (double x : {-half, half})
        for (double y : {-half, half}) {
          const Eigen::Vector3d p = X_CO * t.X_OT * Eigen::Vector3d(x, y, 0.0);
          points.emplace_back(p.x(), p.y(), p.z());
        }
    }
    const cam::Intrinsics& k = camera_.intrinsics;
    const cv::Matx33d K(k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1);
    std::vector<cv::Point2d> image;
    cv::projectPoints(points, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, cv::noArray(), image);
    return image;
  }

  // Plans frame `frame` with the fingertips moved rigidly by `motion` (world frame).
  CapturePlan PlanAfter(RoiPlanner& planner, std::int64_t frame, const Eigen::Isometry3d& motion) {
    std::vector<Eigen::Isometry3d> moved;
    for (const Eigen::Isometry3d& X : X_WT_) moved.push_back(motion * X);
    planner.BeginCapture(frame);
    planner.AddSubframe(X_WC_, moved);
    return planner.Plan();
  }

  cam::CameraConfig camera_;
  cam::TagLayout tags_;
  Eigen::Isometry3d X_WC_, X_WO_;
  std::vector<Eigen::Isometry3d> X_WT_;
};

TEST_F(RoiPlannerTest, RegionHoldsEveryFacingTagAtTheCarriedPoseAndIsOnTheGrid) {
  RoiOptions options;
  options.margin_px = 20;
  RoiPlanner planner(options, camera_, tags_, true, 8);
  planner.Remember(X_WO_, X_WT_);
  // The object turned and shifted with the fingertips since the measurement.
  const Eigen::Isometry3d motion = Pose({0.004, -0.003, 0.002}, Rot(0.05, {0.2, 1, 0.3}));
  const CapturePlan plan = PlanAfter(planner, 1, motion);
  ASSERT_EQ(plan.extent, CaptureExtent::kRegion);
  ASSERT_TRUE(plan.region);
  const cv::Rect r = *plan.region;
  EXPECT_EQ(r.x % 8, 0);
  EXPECT_EQ(r.y % 8, 0);
  EXPECT_TRUE(r.width % 8 == 0 || r.x + r.width == camera_.intrinsics.width);
  EXPECT_TRUE(r.height % 8 == 0 || r.y + r.height == camera_.intrinsics.height);
  const std::vector<cv::Point2d> corners = ProjectedCorners(motion * X_WO_);
  ASSERT_GE(corners.size(), 8u) << "at least two tags face the camera";
  double u0 = corners[0].x, u1 = u0, v0 = corners[0].y, v1 = v0;
  for (const cv::Point2d& c : corners) {
    // Every corner at least the margin inside the region (less half a pixel of rounding).
    EXPECT_GE(c.x - r.x, 20 - 0.5);
    EXPECT_GE(r.x + r.width - 1 - c.x, 20 - 0.5);
    EXPECT_GE(c.y - r.y, 20 - 0.5);
    EXPECT_GE(r.y + r.height - 1 - c.y, 20 - 0.5);
    u0 = std::min(u0, c.x), u1 = std::max(u1, c.x), v0 = std::min(v0, c.y), v1 = std::max(v1, c.y);
  }
  // And not much more than that: the margin and the grid on each side.
  EXPECT_LE(r.width, u1 - u0 + 2 * (20 + 8) + 2);
  EXPECT_LE(r.height, v1 - v0 + 2 * (20 + 8) + 2);
  EXPECT_LT(r.area(), 0.5 * camera_.intrinsics.width * camera_.intrinsics.height);
}

TEST_F(RoiPlannerTest, WholeImageWithoutATrustedPrediction) {
  RoiOptions options;
  options.full_frame_every = 10;
  RoiPlanner planner(options, camera_, tags_, true, 8);
  const Eigen::Isometry3d still = Eigen::Isometry3d::Identity();
  // Nothing measured yet.
  EXPECT_EQ(PlanAfter(planner, 1, still).extent, CaptureExtent::kNoMeasurement);
  planner.Remember(X_WO_, X_WT_);
  EXPECT_EQ(PlanAfter(planner, 1, still).extent, CaptureExtent::kRegion);
  // The periodic check.
  EXPECT_EQ(PlanAfter(planner, 10, still).extent, CaptureExtent::kPeriodicCheck);
  EXPECT_FALSE(PlanAfter(planner, 20, still).region);
  // The object carried out of the image.
  EXPECT_EQ(PlanAfter(planner, 3, Pose({1.0, 0.0, 0.0}, Eigen::Matrix3d::Identity())).extent,
            CaptureExtent::kNoTagPredicted);
  // Carried so near the camera that the region would cover most of the image.
  EXPECT_EQ(PlanAfter(planner, 3, Pose({0.0, 0.0, -0.7}, Eigen::Matrix3d::Identity())).extent,
            CaptureExtent::kRegionTooLarge);
  // A frame without a valid measurement: the next one searches the whole image.
  planner.Remember(std::nullopt, X_WT_);
  EXPECT_EQ(PlanAfter(planner, 4, still).extent, CaptureExtent::kNoMeasurement);
  // Off, by option or because the consumer needs whole images, or with lens distortion.
  options.mode = RoiMode::kOff;
  RoiPlanner off(options, camera_, tags_, true, 8);
  off.Remember(X_WO_, X_WT_);
  EXPECT_EQ(PlanAfter(off, 1, still).extent, CaptureExtent::kOff);
  options.mode = RoiMode::kAuto;
  RoiPlanner whole(options, camera_, tags_, false, 8);
  whole.Remember(X_WO_, X_WT_);
  EXPECT_EQ(PlanAfter(whole, 1, still).extent, CaptureExtent::kOff);
  cam::CameraConfig distorted = camera_;
  distorted.distortion.k1 = 0.05;
  RoiPlanner with_distortion(options, distorted, tags_, true, 8);
  with_distortion.Remember(X_WO_, X_WT_);
  EXPECT_EQ(PlanAfter(with_distortion, 1, still).extent, CaptureExtent::kOff);
}

}  // namespace
}  // namespace vfg::cosim
