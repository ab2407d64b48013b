#include "camera/image_noise.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <vector>

#include "core/error.h"

namespace vfg::cam {
namespace {

constexpr int kTableBits = 13;
constexpr int kTableSize = 1 << kTableBits;
// Noise is added in fixed point with 2^6 steps per grey level.
constexpr int kFixedPointShift = 6;
// Rows per independently seeded stripe.
constexpr int kRowsPerStripe = 32;

// Standard normal quantiles at p = (i + 0.5) / 2^13: a uniform 13-bit draw picks one of them.
const std::vector<double>& QuantileTable() {
  static const std::vector<double> table = [] {
    std::vector<double> t(kTableSize);
    // Upper half by Newton's method on the normal CDF (each start from the previous quantile),
    // lower half by symmetry.
    double x = 0.0;
    for (int i = kTableSize / 2; i < kTableSize; ++i) {
      const double p = (i + 0.5) / kTableSize;
      for (int iter = 0; iter < 100; ++iter) {
        const double cdf = 0.5 * std::erfc(-x / std::sqrt(2.0));
        const double pdf = std::exp(-0.5 * x * x) / std::sqrt(2.0 * M_PI);
        const double step = (p - cdf) / pdf;
        x += step;
        if (std::abs(step) < 1e-13) break;
      }
      t[static_cast<std::size_t>(i)] = x;
      t[static_cast<std::size_t>(kTableSize - 1 - i)] = -x;
    }
    return t;
  }();
  return table;
}

}  // namespace

void AddGaussianNoise(double sigma, std::uint64_t seed, std::int64_t frame_index, cv::Mat* image) {
  if (!(sigma >= 0.0) || !std::isfinite(sigma) || sigma > 1000.0)
    throw vfg::Error(fmt::format("noise sigma must be in [0, 1000] grey levels, got {}", sigma));
  if (image == nullptr || image->depth() != CV_8U)
    throw vfg::Error("Gaussian noise needs an 8-bit image");
  if (sigma == 0.0 || image->empty()) return;

  // The deviates scaled by sigma, in fixed point (a 32 KiB table that stays in cache).
  std::array<std::int32_t, kTableSize> offsets;
  const std::vector<double>& quantiles = QuantileTable();
  for (int i = 0; i < kTableSize; ++i)
    offsets[static_cast<std::size_t>(i)] = static_cast<std::int32_t>(
        std::lround(sigma * quantiles[static_cast<std::size_t>(i)] * (1 << kFixedPointShift)));

  // Stripes of rows, each with its own generator seeded from (seed, frame, stripe), so that the
  // result does not depend on how many threads share the work.
  const int stripes = (image->rows + kRowsPerStripe - 1) / kRowsPerStripe;
  const int row_bytes = image->cols * image->channels();
  constexpr std::int32_t kHalf = 1 << (kFixedPointShift - 1);
  cv::parallel_for_(cv::Range(0, stripes), [&](const cv::Range& range) {
    for (int stripe = range.start; stripe < range.end; ++stripe) {
      const auto index = static_cast<std::uint64_t>(frame_index);
      std::seed_seq sequence{
          static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
          static_cast<std::uint32_t>(index), static_cast<std::uint32_t>(index >> 32),
          static_cast<std::uint32_t>(stripe)};
      std::mt19937_64 generator(sequence);
      // Each 64-bit draw gives the deviates of four bytes (13 of each 16 bits index the table);
      // a row's last draw may leave some unused.
      const int row_end = std::min(image->rows, (stripe + 1) * kRowsPerStripe);
      for (int r = stripe * kRowsPerStripe; r < row_end; ++r) {
        std::uint8_t* p = image->ptr<std::uint8_t>(r);
        for (int i = 0; i < row_bytes; i += 4) {
          std::uint64_t bits = generator();
          const int n = std::min(4, row_bytes - i);
          for (int k = 0; k < n; ++k, bits >>= 16) {
            // Round to the nearest grey level and saturate.
            const std::int32_t value = ((static_cast<std::int32_t>(p[i + k]) << kFixedPointShift) +
                                        offsets[bits & (kTableSize - 1)] + kHalf) >>
                                       kFixedPointShift;
            p[i + k] = static_cast<std::uint8_t>(std::clamp(value, 0, 255));
          }
        }
      }
    }
  });
}

}  // namespace vfg::cam
