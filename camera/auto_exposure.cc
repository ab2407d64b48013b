#include "camera/auto_exposure.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace vfg::cam {

std::optional<double> MeanGreyInside(const cv::Mat& bgr, cv::Point origin,
                                     const std::vector<std::array<cv::Point2d, 4>>& quads) {
  cv::Mat inside = cv::Mat::zeros(bgr.size(), CV_8UC1);
  for (const std::array<cv::Point2d, 4>& q : quads) {
    std::array<cv::Point, 4> corners;
    for (int c = 0; c < 4; ++c)
      corners[c] = cv::Point(static_cast<int>(std::lround(q[c].x)) - origin.x,
                             static_cast<int>(std::lround(q[c].y)) - origin.y);
    cv::fillConvexPoly(inside, corners.data(), 4, cv::Scalar(255));
  }
  const int n = cv::countNonZero(inside);
  if (n == 0) return std::nullopt;
  const cv::Scalar mean = cv::mean(bgr, inside);
  return (mean[0] + mean[1] + mean[2]) / 3.0;
}

double NextGain(const AutoExposure& ae, double gain, double metered_grey) {
  const double error = std::log(ae.target_grey / std::max(metered_grey, 1.0));
  return std::clamp(gain * std::exp(ae.speed * error), ae.min_gain, ae.max_gain);
}

void ApplyGain(double gain, cv::Mat* bgr) { bgr->convertTo(*bgr, -1, gain, 0.0); }

}  // namespace vfg::cam
