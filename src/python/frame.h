#pragma once
// A camera frame and a camera model as Python sees them (vfgrasp.Frame, vfgrasp.Camera).

#include <map>

#include "cosim/camera_setup.h"
#include "cosim/estimator.h"
#include "python_module.h"

namespace vfg::python {

/// One capture: images (B G R colour, depth [m], instance mask; depth and mask empty unless
/// rendered), the part of the camera image they hold (a region of interest, or the whole
/// image), its index and capture time, and the camera pose at mid-exposure.
struct Frame {
  cv::Mat bgr, depth, mask;
  cv::Rect region;
  cosim::CaptureExtent extent = cosim::CaptureExtent::kOff;  ///< a region, or why the whole image
  std::int64_t index = -1;
  double t_capture_s = 0.0;
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
};

/// The frame's images shared with `f` (no copy: they change when the camera renders again).
Frame SharedFrame(const cosim::CapturedFrame& f);
/// The frame's images copied (a snapshot that stays).
Frame CopiedFrame(const cosim::CapturedFrame& f);

/// The camera model and the object's tags, for estimators.
struct Camera {
  int width = 0, height = 0;
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
  Eigen::Matrix<double, 5, 1> distortion = Eigen::Matrix<double, 5, 1>::Zero();  ///< k1 k2 p1 p2 k3
  std::string tag_family;
  /// Each tag's black-square corners in the object frame (4 x 3), in the AprilTag detector's
  /// order (camera/tag_layout.h).
  std::map<int, Eigen::Matrix<double, 4, 3, Eigen::RowMajor>> tag_corners;
};

Camera CameraOf(const cosim::CameraSetup& setup);

}  // namespace vfg::python
