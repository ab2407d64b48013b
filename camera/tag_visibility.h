#pragma once
// Ground truth of what the camera can see of each tag: its projected corners, whether it faces
// the camera, how much of it lies inside the image and how much of it the instance mask shows
// unoccluded. Independent of the detector (it uses the true pose and the rendered mask).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "camera/camera_model.h"
#include "camera/tag_layout.h"

namespace vfg::cam {

struct TagVisibility {
  int id = 0;
  /// Black-square corners projected with the full camera model (distortion included), in the
  /// detector's corner order; pixel centres at integer coordinates.
  std::array<Eigen::Vector2d, 4> corners_px;
  bool faces_camera = false;  ///< printed side toward the camera and in front of it
  double area_px = 0.0;       ///< projected area of the black square (whole, also off-image) [px]
  double in_frame_fraction = 0.0;  ///< part of that area inside the image
  double visible_fraction = 0.0;   ///< part showing the object's instance id in the mask
  /// The same for the whole printed tag, white quiet zone included (edge size * 10 / 8): the
  /// detector needs that white ring to find the black square.
  double visible_fraction_with_quiet_zone = 0.0;
};

/// Visibility of every tag of `layout` for the object at X_CO (object in camera frame).
/// `mask` is the rendered CV_16UC1 instance mask; `object_id` the object's instance id.
std::vector<TagVisibility> ComputeTagVisibility(const CameraConfig& camera, const TagLayout& layout,
                                                const Eigen::Isometry3d& X_CO, const cv::Mat& mask,
                                                std::uint16_t object_id);

}  // namespace vfg::cam
