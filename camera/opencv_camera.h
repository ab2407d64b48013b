#pragma once
// The camera model in OpenCV's types: the one place that turns Intrinsics into the 3x3 camera
// matrix and Distortion into the (k1, k2, p1, p2, k3) vector that cv::projectPoints,
// cv::undistortPoints and cv::solvePnP take.

#include <opencv2/core.hpp>

#include "camera/camera_model.h"

namespace vfg::cam {

/// K = [fx 0 cx; 0 fy cy; 0 0 1] (CV_64F, 3 x 3).
cv::Mat CameraMatrix(const Intrinsics& k);
/// (k1, k2, p1, p2, k3) (CV_64F, 1 x 5).
cv::Mat DistortionVector(const Distortion& d);

}  // namespace vfg::cam
