#pragma once
// Lens distortion applied to rendered images by a remap: the renderer draws an ideal pinhole
// image (with a margin, so that every distorted pixel has a source) and each output pixel samples
// it along the ray that OpenCV's distortion model sends to that pixel. A 3-D point therefore lands
// where cv::projectPoints with the same coefficients puts it.

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <optional>

#include "camera/camera_model.h"

namespace vfg::cam {

/// OpenCV's distortion of normalised image coordinates (x/z, y/z): radial k1, k2, k3 and
/// tangential p1, p2, as in cv::projectPoints.
Eigen::Vector2d DistortNormalized(const Distortion& d, const Eigen::Vector2d& xy);

/// Inverse of DistortNormalized by Newton's method, to 1e-12 in normalised units. Empty where
/// there is no solution on the model's monotonic part (inside the radius where r (1 + k1 r^2 +
/// k2 r^4 + k3 r^6) stops growing, with a positive Jacobian).
std::optional<Eigen::Vector2d> UndistortNormalized(const Distortion& d,
                                                   const Eigen::Vector2d& xy_distorted);

/// Precomputed remap from a pinhole render to the distorted output image.
class LensDistortionRemap {
 public:
  /// Maps for an output camera `output` with distortion `distortion`. The pinhole render covers
  /// the undistorted rays of all output pixels plus a 2-pixel margin, at the output's focal
  /// lengths unless that needs more than `max_render_side` pixels on a side (then the render's
  /// focal lengths shrink to fit). Throws vfg::Error if no output pixel has a valid ray.
  LensDistortionRemap(const Intrinsics& output, const Distortion& distortion, int max_render_side);

  /// Intrinsics the pinhole image must be rendered with.
  const Intrinsics& render_intrinsics() const { return render_; }
  /// Intrinsics of the distorted output image.
  const Intrinsics& output_intrinsics() const { return output_; }
  /// Output pixels beyond the model's monotonic part; they come out 0 (black, no depth, id 0).
  int invalid_pixel_count() const { return invalid_pixels_; }

  /// Bilinear remap of a colour (or grey) pinhole render into `distorted` (output size).
  void RemapLinear(const cv::Mat& pinhole, cv::Mat* distorted) const;
  /// Nearest-neighbour remap (depth, instance mask): each output pixel takes the value of the
  /// pinhole pixel nearest to its ray, so depth stays the z of the surface seen through it.
  void RemapNearest(const cv::Mat& pinhole, cv::Mat* distorted) const;

 private:
  Intrinsics output_;
  Intrinsics render_;
  int invalid_pixels_ = 0;
  cv::Mat linear_xy_, linear_frac_;  // fixed-point maps for cv::remap, INTER_LINEAR
  cv::Mat nearest_xy_;               // rounded integer maps, INTER_NEAREST
};

}  // namespace vfg::cam
