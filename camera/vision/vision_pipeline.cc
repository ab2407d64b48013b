#include "camera/vision/vision_pipeline.h"

#include <fmt/format.h>

#include <opencv2/imgproc.hpp>

namespace vfg::cam {

VisionConfig ParseVisionConfig(const vfg::ConfigNode& node) {
  VisionConfig c;
  if (const std::optional<vfg::ConfigNode> d = node.MaybeChild("detector"))
    c.detector = ParseDetectorConfig(*d);
  if (const std::optional<vfg::ConfigNode> p = node.MaybeChild("pose"))
    c.pose = ParsePoseEstimatorConfig(*p);
  node.Finish();
  return c;
}

VisionConfig LoadVisionConfig(const std::filesystem::path& file) {
  return ParseVisionConfig(vfg::ConfigNode::LoadFile(file));
}

VisionPipeline::VisionPipeline(const VisionConfig& config, const CameraConfig& camera,
                               const TagLayout& layout)
    : detector_(config.detector), verifier_(camera), estimator_(config.pose, camera, layout) {
  detections_.reserve(16);
}

PoseResult VisionPipeline::Process(const cv::Mat& image, TimeUs t_capture_us,
                                   const std::optional<Eigen::Isometry3d>& X_WC,
                                   PoseEstimatorState* state) {
  // One grey image for the detector and the verifier (colour comes in B G R order, as the renderer
  // gives it).
  const cv::Mat* grey = &image;
  if (image.channels() == 3) {
    cv::cvtColor(image, grey_, cv::COLOR_BGR2GRAY);
    grey = &grey_;
  }
  const DetectStatus status = detector_.Detect(*grey, &detections_);
  if (!status.ok) {
    ++state->images;
    return Unavailable{t_capture_us, UnavailableReason::kDetectorFailure, status.message, {}};
  }
  if (estimator_.config().verify_edges)
    for (TagDetection& d : detections_) verifier_.Verify(*grey, &d);
  return estimator_.Estimate(detections_, t_capture_us, X_WC, state);
}

}  // namespace vfg::cam
