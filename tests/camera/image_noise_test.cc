#include "camera/image_noise.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace vfg::cam {
namespace {

cv::Mat Grey(int value) { return cv::Mat(240, 320, CV_8UC3, cv::Scalar::all(value)); }

TEST(ImageNoise, SameSeedAndFrameRepeatOthersDiffer) {
  cv::Mat a = Grey(128), b = Grey(128), other_seed = Grey(128), other_frame = Grey(128);
  AddGaussianNoise(3.0, 42, 7, &a);
  AddGaussianNoise(3.0, 42, 7, &b);
  AddGaussianNoise(3.0, 43, 7, &other_seed);
  AddGaussianNoise(3.0, 42, 8, &other_frame);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a, other_seed, cv::NORM_L1), 0.0);
  EXPECT_GT(cv::norm(a, other_frame, cv::NORM_L1), 0.0);
  // Different streams are not merely shifted copies: about as many pixels differ as noise allows.
  const cv::Mat differs = a.reshape(1) != other_seed.reshape(1);
  EXPECT_GT(cv::countNonZero(differs), static_cast<int>(a.total() * 3 / 2));
}

TEST(ImageNoise, DoesNotDependOnTheThreadCount) {
  const int threads = cv::getNumThreads();
  cv::Mat serial = Grey(90), parallel = Grey(90);
  cv::setNumThreads(1);
  AddGaussianNoise(5.0, 11, 3, &serial);
  cv::setNumThreads(4);
  AddGaussianNoise(5.0, 11, 3, &parallel);
  cv::setNumThreads(threads);
  EXPECT_EQ(cv::norm(serial, parallel, cv::NORM_INF), 0.0);
}

// A region of the image gets exactly the whole image's noise there (regions of interest see
// the same pixels), for regions at odd columns and rows, across stripes, and one pixel wide.
TEST(ImageNoise, RegionGetsTheWholeImagesNoise) {
  cv::Mat whole(240, 320, CV_8UC3);
  cv::randu(whole, 0, 256);
  const cv::Mat clean = whole.clone();
  AddGaussianNoise(4.0, 5, 9, &whole);
  for (const cv::Rect& region : {cv::Rect(0, 0, 320, 240), cv::Rect(13, 29, 101, 77),
                                 cv::Rect(319, 239, 1, 1), cv::Rect(1, 64, 3, 40)}) {
    cv::Mat part = clean(region).clone();
    AddGaussianNoise(4.0, 5, 9, region, 320, &part);
    EXPECT_EQ(cv::norm(part, whole(region), cv::NORM_INF), 0.0) << region;
  }
  cv::Mat wrong(10, 10, CV_8UC3);
  EXPECT_THROW(AddGaussianNoise(4.0, 5, 9, cv::Rect(315, 0, 10, 10), 320, &wrong), vfg::Error);
  EXPECT_THROW(AddGaussianNoise(4.0, 5, 9, cv::Rect(0, 0, 10, 11), 320, &wrong), vfg::Error);
}

TEST(ImageNoise, HasTheRequestedStatistics) {
  const double sigma = 4.0;
  cv::Mat image = Grey(128);
  AddGaussianNoise(sigma, 1, 0, &image);
  cv::Mat diff;
  image.convertTo(diff, CV_64F, 1.0, -128.0);
  cv::Scalar mean, stddev;
  cv::meanStdDev(diff.reshape(1), mean, stddev);
  EXPECT_NEAR(mean[0], 0.0, 0.05);
  // Rounding to integers adds 1/12 grey level^2 of variance.
  EXPECT_NEAR(stddev[0], std::sqrt(sigma * sigma + 1.0 / 12.0), 0.05);
  // Tails: |rounded deviate| >= 9 grey levels where |sigma z| >= 8.5.
  const cv::Mat outliers = cv::abs(diff.reshape(1)) > 8.5;
  const double beyond = cv::countNonZero(outliers);
  EXPECT_NEAR(beyond / static_cast<double>(diff.total() * 3),
              std::erfc(8.5 / sigma / std::sqrt(2.0)), 0.004);
}

TEST(ImageNoise, SaturatesAndIsOffAtZeroSigma) {
  cv::Mat black = Grey(0), white = Grey(255), untouched = Grey(77);
  AddGaussianNoise(10.0, 3, 0, &black);
  AddGaussianNoise(10.0, 3, 0, &white);
  AddGaussianNoise(0.0, 3, 0, &untouched);
  double lo, hi;
  cv::minMaxLoc(black.reshape(1), &lo, &hi);
  EXPECT_EQ(lo, 0.0);
  EXPECT_GT(hi, 20.0);
  cv::minMaxLoc(white.reshape(1), &lo, &hi);
  EXPECT_EQ(hi, 255.0);
  EXPECT_EQ(cv::norm(untouched, Grey(77), cv::NORM_INF), 0.0);
  // Camera realism settings drive the same function.
  ImageRealism realism;
  realism.noise_sigma = 2.0;
  realism.seed = 9;
  cv::Mat via_camera = Grey(100), direct = Grey(100);
  AddCameraNoise(realism, 5, cv::Rect(0, 0, 320, 240), 320, &via_camera);
  AddGaussianNoise(2.0, 9, 5, &direct);
  EXPECT_EQ(cv::norm(via_camera, direct, cv::NORM_INF), 0.0);
}

TEST(ImageNoise, RejectsBadInput) {
  cv::Mat floats(10, 10, CV_32FC1, cv::Scalar(0));
  EXPECT_THROW(AddGaussianNoise(1.0, 1, 0, &floats), vfg::Error);
  cv::Mat image = Grey(1);
  EXPECT_THROW(AddGaussianNoise(-1.0, 1, 0, &image), vfg::Error);
}

}  // namespace
}  // namespace vfg::cam
