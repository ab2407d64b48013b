#pragma once
// Photometric verification of detected tags: the AprilTag library can decode a partly occluded
// tag, or one cut by the image border, and report corners that are not the tag's (apriltag issue
// 375). Its decision margin only looks at the code bits. This check looks at the black border's
// outer edge: along each detected edge the image must step from the black border to the white
// quiet zone, with the step where the detected edge says.

#include <opencv2/core.hpp>

#include "camera/camera_model.h"
#include "camera/vision/tag_detector.h"

namespace vfg::cam {

/// Samples the image across each detected edge (in the undistorted image, mapped through the
/// camera's distortion to read the actual pixels). Stateless apart from the camera model.
class TagEdgeVerifier {
 public:
  explicit TagEdgeVerifier(const CameraConfig& camera);

  /// Fills `detection->edge` from the 8-bit grey image the tag was detected in.
  void Verify(const cv::Mat& grey, TagDetection* detection) const;

 private:
  Intrinsics k_;
  Distortion d_;
};

}  // namespace vfg::cam
