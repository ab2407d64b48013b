#pragma once
// Seeded Gaussian pixel noise for rendered images. The generators are std::mt19937_64 seeded
// from the camera's realism seed, the frame index and a stripe of 32 image rows, so frames differ
// from each other while a run with the same seed repeats bit for bit, however many threads add
// the noise.

#include <cstdint>
#include <opencv2/core.hpp>

#include "camera/camera_model.h"

namespace vfg::cam {

/// Adds zero-mean Gaussian noise of standard deviation `sigma` grey levels independently to every
/// channel of every pixel of an 8-bit image, in place, rounding to the nearest level and
/// saturating to [0, 255]. Normal deviates are the 2^13 quantiles at (i + 0.5) / 2^13 picked
/// uniformly (so tails are cut at +-3.8 sigma), four per generator draw; stripes of rows run in
/// parallel (cv::parallel_for_). sigma = 0 leaves the image untouched. Throws vfg::Error for
/// other image depths or sigma outside [0, 1000].
void AddGaussianNoise(double sigma, std::uint64_t seed, std::int64_t frame_index, cv::Mat* image);

/// The same noise for an image that holds only `region` of an image `image_width` pixels wide:
/// each of its pixels gets exactly the value it would get in the whole image (the generators
/// still run through the draws of the rows above and the columns beside the region, so the
/// cost is that of the region's rows at the whole width).
void AddGaussianNoise(double sigma, std::uint64_t seed, std::int64_t frame_index,
                      const cv::Rect& region, int image_width, cv::Mat* image);

/// AddGaussianNoise with the camera's realism settings (noise_sigma, seed), for an image that
/// holds `region` of the camera's image (the whole of it, or a region of interest).
inline void AddCameraNoise(const ImageRealism& realism, std::int64_t frame_index,
                           const cv::Rect& region, int image_width, cv::Mat* image) {
  AddGaussianNoise(realism.noise_sigma, realism.seed, frame_index, region, image_width, image);
}

}  // namespace vfg::cam
