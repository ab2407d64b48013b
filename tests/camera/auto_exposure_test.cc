// Auto-exposure's parts: metering inside tag quads (of a region too), the gain update and its
// limits, the saturating gain.
#include "camera/auto_exposure.h"

#include <gtest/gtest.h>

#include <cmath>

namespace vfg::cam {
namespace {

std::array<cv::Point2d, 4> Square(double x0, double y0, double side) {
  return {cv::Point2d(x0, y0), cv::Point2d(x0 + side, y0), cv::Point2d(x0 + side, y0 + side),
          cv::Point2d(x0, y0 + side)};
}

TEST(AutoExposure, MetersThePixelsInsideTheQuadsOfAWholeImageOrARegion) {
  cv::Mat whole(80, 100, CV_8UC3, cv::Scalar(50, 50, 50));
  whole(cv::Rect(20, 10, 31, 31)).setTo(cv::Scalar(180, 200, 220));  // mean grey 200
  const std::vector<std::array<cv::Point2d, 4>> quads = {Square(20, 10, 30)};
  ASSERT_TRUE(MeanGreyInside(whole, {0, 0}, quads).has_value());
  EXPECT_NEAR(*MeanGreyInside(whole, {0, 0}, quads), 200.0, 1e-9);
  // The same pixels held by a region whose top-left pixel is (15, 5).
  const cv::Mat region = whole(cv::Rect(15, 5, 60, 50)).clone();
  EXPECT_EQ(*MeanGreyInside(region, {15, 5}, quads), *MeanGreyInside(whole, {0, 0}, quads));
  EXPECT_FALSE(MeanGreyInside(whole, {0, 0}, {}).has_value());
}

TEST(AutoExposure, GainMovesTowardTheTargetWithinItsLimits) {
  AutoExposure ae;
  ae.target_grey = 100.0;
  ae.speed = 1.0;
  EXPECT_NEAR(NextGain(ae, 1.0, 50.0), 2.0, 1e-12);
  EXPECT_NEAR(NextGain(ae, 2.0, 100.0), 2.0, 1e-12);  // on target: holds
  ae.speed = 0.5;
  EXPECT_NEAR(NextGain(ae, 1.0, 50.0), std::sqrt(2.0), 1e-12);
  EXPECT_EQ(NextGain(ae, 7.0, 1.0), ae.max_gain);
  EXPECT_EQ(NextGain(ae, 0.3, 254.0 * 8), ae.min_gain);
}

TEST(AutoExposure, GainRoundsAndSaturates) {
  cv::Mat img(1, 3, CV_8UC3, cv::Scalar(10, 100, 200));
  ApplyGain(1.5, &img);
  const cv::Vec3b p = img.at<cv::Vec3b>(0, 0);
  EXPECT_EQ(p[0], 15);
  EXPECT_EQ(p[1], 150);
  EXPECT_EQ(p[2], 255);
}

}  // namespace
}  // namespace vfg::cam
