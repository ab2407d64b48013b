#include "app/image_io.h"

#include <fmt/format.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "cosim/scene_builder.h"

namespace vfg::app {

cv::Mat FalseColourDepth(const cv::Mat& depth) {
  const cv::Mat valid = depth > 0;
  double lo = 0, hi = 1;
  if (cv::countNonZero(valid) > 0) cv::minMaxLoc(depth, &lo, &hi, nullptr, nullptr, valid);
  cv::Mat scaled;
  depth.convertTo(scaled, CV_8U, 255.0 / std::max(hi - lo, 1e-6),
                  -lo * 255.0 / std::max(hi - lo, 1e-6));
  cv::Mat colour;
  cv::applyColorMap(scaled, colour, cv::COLORMAP_TURBO);
  colour.setTo(cv::Scalar(0, 0, 0), ~valid);
  return colour;
}

cv::Mat FalseColourMask(const cv::Mat& mask) {
  namespace id = cosim::instance;
  cv::Mat colour(mask.size(), CV_8UC3, cv::Scalar(0, 0, 0));
  for (int r = 0; r < mask.rows; ++r) {
    const std::uint16_t* m = mask.ptr<std::uint16_t>(r);
    cv::Vec3b* c = colour.ptr<cv::Vec3b>(r);
    for (int k = 0; k < mask.cols; ++k) {
      switch (m[k]) {  // B, G, R
        case id::kBackground:
          c[k] = {0, 0, 0};
          break;
        case id::kObject:
          c[k] = {40, 160, 255};
          break;
        case id::kFingerBase:
          c[k] = {230, 120, 40};
          break;
        case id::kFingerBase + 1:
          c[k] = {60, 200, 60};
          break;
        case id::kFingerBase + 2:
          c[k] = {60, 60, 220};
          break;
        case id::kArm:
          c[k] = {150, 150, 150};
          break;
        case id::kTable:
          c[k] = {60, 90, 120};
          break;
        default:
          c[k] = {static_cast<uchar>(200 - 15 * (m[k] % 8)), 60, 170};
          break;
      }
    }
  }
  return colour;
}

void WritePng(const std::filesystem::path& file, const cv::Mat& image) {
  bool ok = false;
  try {
    ok = cv::imwrite(file.string(), image);
  } catch (const cv::Exception& e) {
    throw vfg::Error(fmt::format("{}: cannot be written: {}", file.string(), e.what()));
  }
  if (!ok) throw vfg::Error(fmt::format("{}: cannot be written", file.string()));
}

}  // namespace vfg::app
