#include "camera/render/lens_distortion.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "core/error.h"

namespace vfg::cam {
namespace {

constexpr double kMarginPx = 2.0;

// Value and Jacobian of the distortion at xy.
void DistortWithJacobian(const Distortion& d, const Eigen::Vector2d& xy, Eigen::Vector2d* value,
                         Eigen::Matrix2d* J) {
  const double x = xy.x(), y = xy.y();
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (d.k1 + r2 * (d.k2 + r2 * d.k3));
  // g = d(radial)/d(r^2).
  const double g = d.k1 + r2 * (2.0 * d.k2 + 3.0 * r2 * d.k3);
  *value = Eigen::Vector2d(x * radial + 2.0 * d.p1 * x * y + d.p2 * (r2 + 2.0 * x * x),
                           y * radial + d.p1 * (r2 + 2.0 * y * y) + 2.0 * d.p2 * x * y);
  const double cross = 2.0 * x * y * g + 2.0 * d.p1 * x + 2.0 * d.p2 * y;
  (*J)(0, 0) = radial + 2.0 * x * x * g + 2.0 * d.p1 * y + 6.0 * d.p2 * x;
  (*J)(0, 1) = cross;
  (*J)(1, 0) = cross;
  (*J)(1, 1) = radial + 2.0 * y * y * g + 6.0 * d.p1 * y + 2.0 * d.p2 * x;
}

// Radius where r * radial(r) stops increasing (the radial model folds back), or infinity.
double FoldRadius(const Distortion& d) {
  // d/dr [r (1 + k1 r^2 + k2 r^4 + k3 r^6)] = 1 + 3 k1 r^2 + 5 k2 r^4 + 7 k3 r^6, scanned
  // finely up to r = 20 (a 174 degree field of view), then refined by bisection.
  const auto slope = [&](double r) {
    const double r2 = r * r;
    return 1.0 + r2 * (3.0 * d.k1 + r2 * (5.0 * d.k2 + r2 * 7.0 * d.k3));
  };
  const double step = 1e-3;
  for (double r = step; r <= 20.0; r += step) {
    if (slope(r) <= 0.0) {
      double lo = r - step, hi = r;
      for (int i = 0; i < 60; ++i) {
        const double mid = 0.5 * (lo + hi);
        (slope(mid) > 0.0 ? lo : hi) = mid;
      }
      return lo;
    }
  }
  return std::numeric_limits<double>::infinity();
}

std::optional<Eigen::Vector2d> Undistort(const Distortion& d, const Eigen::Vector2d& target,
                                         double fold_radius) {
  // Newton from the distorted point, halving steps that do not reduce the residual.
  Eigen::Vector2d xy = target, value;
  Eigen::Matrix2d J;
  DistortWithJacobian(d, xy, &value, &J);
  double residual = (value - target).norm();
  for (int iter = 0; iter < 50 && residual > 1e-12; ++iter) {
    if (!(J.determinant() > 1e-12)) return std::nullopt;
    const Eigen::Vector2d step = J.inverse() * (target - value);
    double scale = 1.0;
    bool improved = false;
    for (int halving = 0; halving < 30; ++halving, scale *= 0.5) {
      const Eigen::Vector2d trial = xy + scale * step;
      Eigen::Vector2d trial_value;
      Eigen::Matrix2d trial_J;
      DistortWithJacobian(d, trial, &trial_value, &trial_J);
      const double trial_residual = (trial_value - target).norm();
      if (trial_residual < residual) {
        xy = trial;
        value = trial_value;
        J = trial_J;
        residual = trial_residual;
        improved = true;
        break;
      }
    }
    if (!improved) break;
  }
  if (!(residual <= 1e-12) || !(J.determinant() > 0.0) || !(xy.norm() < fold_radius))
    return std::nullopt;
  return xy;
}

}  // namespace

Eigen::Vector2d DistortNormalized(const Distortion& d, const Eigen::Vector2d& xy) {
  Eigen::Vector2d value;
  Eigen::Matrix2d J;
  DistortWithJacobian(d, xy, &value, &J);
  return value;
}

std::optional<Eigen::Vector2d> UndistortNormalized(const Distortion& d,
                                                   const Eigen::Vector2d& xy_distorted) {
  return Undistort(d, xy_distorted, FoldRadius(d));
}

LensDistortionRemap::LensDistortionRemap(const Intrinsics& output, const Distortion& distortion,
                                         int max_render_side)
    : output_(output) {
  const int W = output.width, H = output.height;
  const double fold = FoldRadius(distortion);

  // Undistorted ray (x/z, y/z) of every output pixel centre; NaN where there is none.
  cv::Mat ray_x(H, W, CV_64FC1), ray_y(H, W, CV_64FC1);
  double x_min = std::numeric_limits<double>::infinity(), x_max = -x_min;
  double y_min = x_min, y_max = -x_min;
  for (int v = 0; v < H; ++v) {
    auto* rx = ray_x.ptr<double>(v);
    auto* ry = ray_y.ptr<double>(v);
    for (int u = 0; u < W; ++u) {
      const Eigen::Vector2d xy_d((u - output.cx) / output.fx, (v - output.cy) / output.fy);
      const std::optional<Eigen::Vector2d> xy = Undistort(distortion, xy_d, fold);
      if (!xy) {
        rx[u] = ry[u] = std::numeric_limits<double>::quiet_NaN();
        ++invalid_pixels_;
        continue;
      }
      rx[u] = xy->x();
      ry[u] = xy->y();
      x_min = std::min(x_min, xy->x());
      x_max = std::max(x_max, xy->x());
      y_min = std::min(y_min, xy->y());
      y_max = std::max(y_max, xy->y());
    }
  }
  if (invalid_pixels_ == W * H)
    throw vfg::Error("lens distortion: no output pixel has a ray inside the model's valid range");

  // Render intrinsics: the output's focal lengths, shrunk if the covering image would be too big.
  const double need_w = output.fx * (x_max - x_min) + 2.0 * kMarginPx + 2.0;
  const double need_h = output.fy * (y_max - y_min) + 2.0 * kMarginPx + 2.0;
  const double scale = std::min({1.0, max_render_side / need_w, max_render_side / need_h});
  render_.fx = output.fx * scale;
  render_.fy = output.fy * scale;
  render_.cx = kMarginPx - render_.fx * x_min;
  render_.cy = kMarginPx - render_.fy * y_min;
  render_.width = static_cast<int>(std::ceil(render_.fx * x_max + render_.cx + kMarginPx)) + 1;
  render_.height = static_cast<int>(std::ceil(render_.fy * y_max + render_.cy + kMarginPx)) + 1;

  // Source pixel of each output pixel in the render (far outside where there is no ray).
  cv::Mat map_x(H, W, CV_32FC1), map_y(H, W, CV_32FC1);
  for (int v = 0; v < H; ++v) {
    const auto* rx = ray_x.ptr<double>(v);
    const auto* ry = ray_y.ptr<double>(v);
    auto* mx = map_x.ptr<float>(v);
    auto* my = map_y.ptr<float>(v);
    for (int u = 0; u < W; ++u) {
      const bool valid = !std::isnan(rx[u]);
      mx[u] = valid ? static_cast<float>(render_.fx * rx[u] + render_.cx) : -1000.0f;
      my[u] = valid ? static_cast<float>(render_.fy * ry[u] + render_.cy) : -1000.0f;
    }
  }
  cv::convertMaps(map_x, map_y, linear_xy_, linear_frac_, CV_16SC2, false);
  cv::Mat unused;
  cv::convertMaps(map_x, map_y, nearest_xy_, unused, CV_16SC2, true);
}

void LensDistortionRemap::RemapLinear(const cv::Mat& pinhole, cv::Mat* distorted) const {
  if (pinhole.cols != render_.width || pinhole.rows != render_.height)
    throw vfg::Error(fmt::format("lens distortion: pinhole image is {}x{}, expected {}x{}",
                                 pinhole.cols, pinhole.rows, render_.width, render_.height));
  cv::remap(pinhole, *distorted, linear_xy_, linear_frac_, cv::INTER_LINEAR, cv::BORDER_CONSTANT,
            cv::Scalar::all(0));
}

void LensDistortionRemap::RemapNearest(const cv::Mat& pinhole, cv::Mat* distorted) const {
  if (pinhole.cols != render_.width || pinhole.rows != render_.height)
    throw vfg::Error(fmt::format("lens distortion: pinhole image is {}x{}, expected {}x{}",
                                 pinhole.cols, pinhole.rows, render_.width, render_.height));
  cv::remap(pinhole, *distorted, nearest_xy_, cv::noArray(), cv::INTER_NEAREST, cv::BORDER_CONSTANT,
            cv::Scalar::all(0));
}

}  // namespace vfg::cam
