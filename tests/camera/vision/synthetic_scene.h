#pragma once
// TEST-ONLY image generator with exact ground truth, standing in for the OSMesa renderer in the
// vision tests. Flat rectangles (plain grey or textured with a tag pattern) are ray-cast through
// the exact camera model, distortion included: every output pixel is the mean of S x S sub-pixel
// samples (a box filter over the pixel's area), so edges are antialiased without bias and a tag
// corner lands exactly where the camera model projects it. Not a product renderer.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <vector>

#include "camera/camera_model.h"
#include "camera/tag_layout.h"

namespace vfg::cam::testing {

/// A flat rectangle in the camera frame. Its frame Q has the rectangle in the plane z_Q = 0 and
/// z_Q pointing away from the visible side (as the tag frame's z_T points into the face).
struct SyntheticQuad {
  Eigen::Isometry3d X_CQ = Eigen::Isometry3d::Identity();
  Eigen::Vector2d x_range{-0.05, 0.05};  ///< extent along x_Q [m]
  Eigen::Vector2d y_range{-0.05, 0.05};  ///< extent along y_Q [m]
  /// Optional convex outline (x_Q, y_Q) inside the ranges, either winding; empty: the rectangle.
  std::vector<Eigen::Vector2d> outline;
  /// Optional CV_8UC1 texture stretched over the extent, column 0 at x_range[0], row 0 at
  /// y_range[0], sampled nearest (cells stay sharp). Empty: the quad is a uniform `grey`.
  cv::Mat texture;
  double grey = 128.0;
};

/// What the camera sees: quads in front of a uniform background.
struct SyntheticScene {
  std::vector<SyntheticQuad> quads;
  double background = 90.0;
  /// Grey of a quad seen from behind (the inside of an open solid).
  double back_face_grey = 50.0;
};

/// Grey levels of a printed tag under the synthetic "lighting".
struct TagShade {
  double black = 25.0;
  double white = 230.0;
};

/// Adds tag36h11 `id` with its tag frame at X_CT (apriltag's convention, as in tag_layout.h) and
/// black-square edge `size_m`; the quad also carries the white quiet zone.
void AddTag(SyntheticScene* scene, int id, double size_m, const Eigen::Isometry3d& X_CT,
            TagShade shade = {});

/// The tagged object of `layout` at X_CO: each face a grey rectangle, each tag on top of it.
SyntheticScene ObjectScene(const TagLayout& layout, const Eigen::Isometry3d& X_CO,
                           double face_grey = 160.0, TagShade shade = {});

/// Renders scenes for one camera (intrinsics and distortion of `camera`).
class SyntheticCamera {
 public:
  explicit SyntheticCamera(const CameraConfig& camera, int supersample = 4);

  /// CV_8UC1 image of the scene, width x height of the camera.
  cv::Mat Render(const SyntheticScene& scene) const;

  /// Pixel (OpenCV convention, distorted) of a point in the camera frame.
  cv::Point2d Project(const Eigen::Vector3d& p_C) const;

  const CameraConfig& camera() const { return camera_; }

 private:
  // Normalised undistorted ray (x/z, y/z) of sub-pixel sample (i, j) of the supersampled grid.
  Eigen::Vector2d Ray(int i, int j) const;

  CameraConfig camera_;
  int s_;
  // With distortion: precomputed rays of the supersampled grid (row-major), else empty.
  std::vector<Eigen::Vector2f> rays_;
};

}  // namespace vfg::cam::testing
