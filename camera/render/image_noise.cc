#include "camera/render/image_noise.h"

#include <fmt/format.h>

#include <cmath>
#include <random>
#include <vector>

#include "core/error.h"

namespace vfg::cam {
namespace {

constexpr int kHalfTableSize = 1 << 15;

// Standard normal quantiles at p = 0.5 + (j + 0.5) / 2^16, j = 0 .. 2^15 - 1. With a random sign
// they are the 2^16 quantiles at (i + 0.5) / 2^16, so a uniform 16-bit draw picks one of them.
const std::vector<float>& HalfQuantileTable() {
  static const std::vector<float> table = [] {
    std::vector<float> t(kHalfTableSize);
    double x = 0.0;  // quantiles increase with j: start Newton from the previous one
    for (int j = 0; j < kHalfTableSize; ++j) {
      const double p = 0.5 + (j + 0.5) / (2.0 * kHalfTableSize);
      for (int iter = 0; iter < 100; ++iter) {
        const double cdf = 0.5 * std::erfc(-x / std::sqrt(2.0));
        const double pdf = std::exp(-0.5 * x * x) / std::sqrt(2.0 * M_PI);
        const double step = (p - cdf) / pdf;
        x += step;
        if (std::abs(step) < 1e-13) break;
      }
      t[static_cast<std::size_t>(j)] = static_cast<float>(x);
    }
    return t;
  }();
  return table;
}

}  // namespace

void AddGaussianNoise(double sigma, std::uint64_t seed, std::int64_t frame_index, cv::Mat* image) {
  if (!(sigma >= 0.0) || !std::isfinite(sigma))
    throw vfg::Error(fmt::format("noise sigma must be finite and >= 0, got {}", sigma));
  if (image == nullptr || image->depth() != CV_8U)
    throw vfg::Error("Gaussian noise needs an 8-bit image");
  if (sigma == 0.0 || image->empty()) return;

  // Generator for this (seed, frame): both 64-bit values enter the seed sequence whole.
  const auto index = static_cast<std::uint64_t>(frame_index);
  std::seed_seq sequence{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                         static_cast<std::uint32_t>(index),
                         static_cast<std::uint32_t>(index >> 32)};
  std::mt19937_64 generator(sequence);

  // Each 64-bit draw gives four 16-bit deviates: low bit = sign, other 15 bits = quantile index.
  const float* quantiles = HalfQuantileTable().data();
  const auto s = static_cast<float>(sigma);
  const int row_bytes = image->cols * image->channels();
  std::uint64_t bits = 0;
  int deviates_left = 0;
  for (int r = 0; r < image->rows; ++r) {
    std::uint8_t* p = image->ptr<std::uint8_t>(r);
    for (int i = 0; i < row_bytes; ++i) {
      if (deviates_left == 0) {
        bits = generator();
        deviates_left = 4;
      }
      const auto word = static_cast<std::uint32_t>(bits & 0xFFFFu);
      bits >>= 16;
      --deviates_left;
      const float magnitude = quantiles[word >> 1];
      const float deviate = (word & 1u) ? -magnitude : magnitude;
      p[i] = cv::saturate_cast<std::uint8_t>(static_cast<float>(p[i]) + s * deviate);
    }
  }
}

}  // namespace vfg::cam
