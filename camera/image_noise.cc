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
  if (image == nullptr) throw vfg::Error("Gaussian noise needs an 8-bit image");
  AddGaussianNoise(sigma, seed, frame_index, cv::Rect(0, 0, image->cols, image->rows), image->cols,
                   image);
}

void AddGaussianNoise(double sigma, std::uint64_t seed, std::int64_t frame_index,
                      const cv::Rect& region, int image_width, cv::Mat* image) {
  if (!(sigma >= 0.0) || !std::isfinite(sigma) || sigma > 1000.0)
    throw vfg::Error(fmt::format("noise sigma must be in [0, 1000] grey levels, got {}", sigma));
  if (image == nullptr || image->depth() != CV_8U)
    throw vfg::Error("Gaussian noise needs an 8-bit image");
  if (image->size() != region.size() || region.x < 0 || region.y < 0 ||
      region.x + region.width > image_width)
    throw vfg::Error(fmt::format(
        "Gaussian noise: a {}x{} image does not fit region {}x{} at "
        "({}, {}) of a {}-pixel-wide image",
        image->cols, image->rows, region.width, region.height, region.x, region.y, image_width));
  if (sigma == 0.0 || image->empty()) return;
  // The deviates scaled by sigma, in fixed point (a 32 KiB table that stays in cache).
  std::array<std::int32_t, kTableSize> offsets;
  const std::vector<double>& quantiles = QuantileTable();
  for (int i = 0; i < kTableSize; ++i)
    offsets[static_cast<std::size_t>(i)] = static_cast<std::int32_t>(
        std::lround(sigma * quantiles[static_cast<std::size_t>(i)] * (1 << kFixedPointShift)));
  // Stripes of rows of the whole image, each with its own generator seeded from (seed, frame,
  // stripe), so that the result depends neither on how many threads share the work nor on the
  // region (a region's pixels get the values the whole image would: the generator runs through
  // the stripe's draws before and beside the region, unused).
  const int channels = image->channels();
  const int row_bytes = image_width * channels;
  const int row_draws = (row_bytes + 3) / 4;
  const int first_byte = region.x * channels, end_byte = first_byte + image->cols * channels;
  const int first_stripe = region.y / kRowsPerStripe;
  const int end_stripe = (region.y + region.height + kRowsPerStripe - 1) / kRowsPerStripe;
  constexpr std::int32_t kHalf = 1 << (kFixedPointShift - 1);
  cv::parallel_for_(cv::Range(first_stripe, end_stripe), [&](const cv::Range& range) {
    for (int stripe = range.start; stripe < range.end; ++stripe) {
      const auto index = static_cast<std::uint64_t>(frame_index);
      std::seed_seq sequence{
          static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
          static_cast<std::uint32_t>(index), static_cast<std::uint32_t>(index >> 32),
          static_cast<std::uint32_t>(stripe)};
      std::mt19937_64 generator(sequence);
      // Each 64-bit draw gives the deviates of four bytes (13 of each 16 bits index the table);
      // a row's last draw may leave some unused.
      const int row_begin = stripe * kRowsPerStripe;
      const int row_end = std::min(region.y + region.height, row_begin + kRowsPerStripe);
      if (region.y > row_begin)
        generator.discard(static_cast<unsigned long long>(region.y - row_begin) * row_draws);
      for (int r = std::max(row_begin, region.y); r < row_end; ++r) {
        std::uint8_t* row = image->ptr<std::uint8_t>(r - region.y);
        const int first_draw = first_byte / 4, end_draw = (end_byte + 3) / 4;
        generator.discard(static_cast<unsigned long long>(first_draw));
        for (int d = first_draw; d < end_draw; ++d) {
          std::uint64_t bits = generator();
          const int i = 4 * d;
          for (int k = 0; k < 4; ++k, bits >>= 16) {
            if (i + k < first_byte || i + k >= end_byte) continue;
            // Round to the nearest grey level and saturate.
            std::uint8_t& byte = row[i + k - first_byte];
            const std::int32_t value = ((static_cast<std::int32_t>(byte) << kFixedPointShift) +
                                        offsets[bits & (kTableSize - 1)] + kHalf) >>
                                       kFixedPointShift;
            byte = static_cast<std::uint8_t>(std::clamp(value, 0, 255));
          }
        }
        generator.discard(static_cast<unsigned long long>(row_draws - end_draw));
      }
    }
  });
}

}  // namespace vfg::cam
