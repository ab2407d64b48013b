#pragma once
// Seeded Gaussian pixel noise for rendered images. The generator is std::mt19937_64 seeded from
// the camera's realism seed and the frame index, so frames differ from each other while a run
// with the same seed repeats bit for bit.

#include <cstdint>
#include <opencv2/core.hpp>

#include "camera/camera_model.h"

namespace vfg::cam {

/// Adds zero-mean Gaussian noise of standard deviation `sigma` grey levels independently to every
/// channel of every pixel of an 8-bit image (CV_8UC1/3/4), in place, rounding and saturating to
/// [0, 255]. Normal deviates come from a table of 2^16 quantiles (exact to the table's
/// resolution, tails cut at +-4.3 sigma), four per generator draw, so that noise costs about a
/// millisecond per VGA frame. sigma = 0 leaves the image untouched. Throws vfg::Error for other
/// image types or a negative sigma.
void AddGaussianNoise(double sigma, std::uint64_t seed, std::int64_t frame_index, cv::Mat* image);

/// AddGaussianNoise with the camera's realism settings (noise_sigma, seed).
inline void AddCameraNoise(const ImageRealism& realism, std::int64_t frame_index, cv::Mat* image) {
  AddGaussianNoise(realism.noise_sigma, realism.seed, frame_index, image);
}

}  // namespace vfg::cam
