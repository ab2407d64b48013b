#pragma once
// Writing rendered images for people: PNGs of colour, false-colour depth and instance masks.

#include <filesystem>
#include <opencv2/core.hpp>

namespace vfg::app {

/// Depth [m] (0 = no surface) as a TURBO false-colour image (near = blue, far = red; black = 0).
cv::Mat FalseColourDepth(const cv::Mat& depth);

/// Instance ids as colours (background black, object orange, thumb/fingers blue/green/red,
/// arm grey, table brown, occluders violet).
cv::Mat FalseColourMask(const cv::Mat& mask);

/// cv::imwrite that throws vfg::Error naming the file on failure.
void WritePng(const std::filesystem::path& file, const cv::Mat& image);

}  // namespace vfg::app
