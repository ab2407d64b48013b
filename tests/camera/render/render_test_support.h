#pragma once
// Helpers shared by the renderer tests: test cameras, flat materials, an analytic ray caster for
// boxes, spheres and cylinders (independent of the renderer's tessellation) and blob centroids.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "camera/camera_model.h"
#include "camera/render/scene.h"

namespace vfg::cam::test {

inline CameraConfig TestCamera(int width, int height, double fx, double fy, double cx, double cy) {
  CameraConfig c;
  c.name = "test";
  c.intrinsics.width = width;
  c.intrinsics.height = height;
  c.intrinsics.fx = fx;
  c.intrinsics.fy = fy;
  c.intrinsics.cx = cx;
  c.intrinsics.cy = cy;
  c.clip.near_m = 0.05;
  c.clip.far_m = 20.0;
  return c;
}

/// Unlit material: every pixel of the surface has exactly `rgb`.
inline Material Flat(const Eigen::Vector3f& rgb) { return Material{rgb, 1.0f, 0.0f, 0.0f, 1.0f}; }

inline Eigen::Isometry3d Pose(const Eigen::Vector3d& p,
                              const Eigen::Matrix3d& R = Eigen::Matrix3d::Identity()) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R;
  X.translation() = p;
  return X;
}

inline Eigen::Matrix3d Rot(double angle, const Eigen::Vector3d& axis) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

/// A ray hit: parameter t along the ray and the outward unit normal there (world frame).
struct Hit {
  double t = std::numeric_limits<double>::infinity();
  Eigen::Vector3d normal_W = Eigen::Vector3d::Zero();
};

/// Exact intersection of the ray o + t d (t > 0) with a box, sphere or cylinder shape.
inline std::optional<Hit> RayCast(const SceneShape& s, const Eigen::Vector3d& o_W,
                                  const Eigen::Vector3d& d_W) {
  const Eigen::Isometry3d X_SW = s.X_WS.inverse();
  const Eigen::Vector3d o = X_SW * o_W, d = X_SW.linear() * d_W;
  Hit best;
  Eigen::Vector3d n_S = Eigen::Vector3d::Zero();
  const auto consider = [&](double t, const Eigen::Vector3d& n) {
    if (t > 1e-9 && t < best.t) {
      best.t = t;
      n_S = n;
    }
  };
  if (s.kind == ShapeKind::kBox) {
    // Each face plane, keeping hits inside the face.
    const Eigen::Vector3d h = s.half_extents_m;
    for (int a = 0; a < 3; ++a) {
      if (std::abs(d[a]) < 1e-15) continue;
      for (double sign : {-1.0, 1.0}) {
        const double t = (sign * h[a] - o[a]) / d[a];
        const Eigen::Vector3d p = o + t * d;
        const int b = (a + 1) % 3, c = (a + 2) % 3;
        if (std::abs(p[b]) <= h[b] && std::abs(p[c]) <= h[c]) {
          Eigen::Vector3d n = Eigen::Vector3d::Zero();
          n[a] = sign;
          consider(t, n);
        }
      }
    }
  } else if (s.kind == ShapeKind::kSphere) {
    const double r = s.radius_m;
    const double b = o.dot(d), c = o.squaredNorm() - r * r, a = d.squaredNorm();
    const double disc = b * b - a * c;
    if (disc >= 0.0) {
      for (double t : {(-b - std::sqrt(disc)) / a, (-b + std::sqrt(disc)) / a})
        consider(t, (o + t * d) / r);
    }
  } else if (s.kind == ShapeKind::kCylinder) {
    const double r = s.radius_m, half = 0.5 * s.length_m;
    // Side (x^2 + y^2 = r^2, |z| <= half).
    const double a = d.x() * d.x() + d.y() * d.y();
    if (a > 1e-15) {
      const double b = o.x() * d.x() + o.y() * d.y();
      const double c = o.x() * o.x() + o.y() * o.y() - r * r;
      const double disc = b * b - a * c;
      if (disc >= 0.0) {
        for (double t : {(-b - std::sqrt(disc)) / a, (-b + std::sqrt(disc)) / a}) {
          const Eigen::Vector3d p = o + t * d;
          if (std::abs(p.z()) <= half) consider(t, Eigen::Vector3d(p.x() / r, p.y() / r, 0.0));
        }
      }
    }
    // Caps.
    if (std::abs(d.z()) > 1e-15) {
      for (double sign : {-1.0, 1.0}) {
        const double t = (sign * half - o.z()) / d.z();
        const Eigen::Vector3d p = o + t * d;
        if (p.x() * p.x() + p.y() * p.y() <= r * r) consider(t, Eigen::Vector3d(0, 0, sign));
      }
    }
  }
  if (!std::isfinite(best.t)) return std::nullopt;
  best.normal_W = s.X_WS.linear() * n_S;
  return best;
}

/// Ray through pixel (u, v) of a pinhole camera, in the world, with unit z in the camera frame
/// (so the hit parameter t is the camera-frame depth z).
inline Eigen::Vector3d PixelRay(const Intrinsics& k, const Eigen::Isometry3d& X_WC, double u,
                                double v) {
  return X_WC.linear() * Eigen::Vector3d((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);
}

/// Nearest shape hit along the ray of pixel (u, v): index into shapes and the hit.
inline std::optional<std::pair<std::size_t, Hit>> CastPixel(const std::vector<SceneShape>& shapes,
                                                            const Intrinsics& k,
                                                            const Eigen::Isometry3d& X_WC, double u,
                                                            double v) {
  const Eigen::Vector3d d = PixelRay(k, X_WC, u, v);
  std::optional<std::pair<std::size_t, Hit>> best;
  for (std::size_t i = 0; i < shapes.size(); ++i) {
    const std::optional<Hit> hit = RayCast(shapes[i], X_WC.translation(), d);
    if (hit && (!best || hit->t < best->second.t)) best = std::make_pair(i, *hit);
  }
  return best;
}

/// Centroid (u, v) of the non-zero pixels of an 8-bit mask; empty if there are none.
inline std::optional<Eigen::Vector2d> Centroid(const cv::Mat& mask8) {
  double su = 0.0, sv = 0.0, n = 0.0;
  for (int v = 0; v < mask8.rows; ++v)
    for (int u = 0; u < mask8.cols; ++u)
      if (mask8.at<std::uint8_t>(v, u) != 0) {
        su += u;
        sv += v;
        n += 1.0;
      }
  if (n == 0.0) return std::nullopt;
  return Eigen::Vector2d(su / n, sv / n);
}

}  // namespace vfg::cam::test
