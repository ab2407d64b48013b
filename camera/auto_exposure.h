#pragma once
// Camera auto-exposure (gain): each frame's image is scaled by a gain that the camera sets from
// the frame before, metered on the tags it used for the object's pose — the way a camera meters
// on a detected face — or, without a pose, on every detected tag of the layout (found, but
// rejected by a gate: too dark to decode firmly, say): the mean grey of those pixels is driven
// toward a target, a fraction `speed` of the (logarithmic) error per frame, within [min_gain,
// max_gain]; with no tag detected the gain holds. Metering on tags keeps regions of interest
// exact: the tags lie inside the region, so a region and the whole image meter the same pixels
// and set the same gain.

#include <array>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "core/field_list.h"

namespace vfg::cam {

struct AutoExposure {
  bool enabled = false;
  /// Mean grey (B + G + R) / 3 of the metered tags' pixels to aim at [grey levels]: a tag's
  /// black and white cells average to about this when its white reads ~200.
  double target_grey = 105.0;
  double min_gain = 0.25, max_gain = 8.0;
  /// Fraction of the log error corrected per frame (1: all at once).
  double speed = 0.5;

  template <class Self, class V>
  static void Fields(Self& s, V& v) {
    v("enabled", s.enabled);
    v("target_grey", s.target_grey, Between(1, 254, "grey levels"));
    v("min_gain", s.min_gain, AboveUpTo(0, 1));
    v("max_gain", s.max_gain, Between(1, 64));
    v("speed", s.speed, AboveUpTo(0, 1));
  }
};

/// Mean grey of the pixels inside `quads` (whole-image pixel coordinates, corners in order) in
/// `bgr`, an 8-bit B G R image holding the region of the whole image whose top-left pixel is
/// `origin`; nullopt when no pixel is inside.
std::optional<double> MeanGreyInside(const cv::Mat& bgr, cv::Point origin,
                                     const std::vector<std::array<cv::Point2d, 4>>& quads);

/// The gain for the next frame after one taken with `gain` metered `metered_grey`.
double NextGain(const AutoExposure& ae, double gain, double metered_grey);

/// Scales every channel of an 8-bit image by `gain`, rounding and saturating to [0, 255].
void ApplyGain(double gain, cv::Mat* bgr);

}  // namespace vfg::cam
