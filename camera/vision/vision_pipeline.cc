#include "camera/vision/vision_pipeline.h"

#include <fmt/format.h>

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
    : detector_(config.detector), estimator_(config.pose, camera, layout) {
  detections_.reserve(16);
}

PoseResult VisionPipeline::Process(const cv::Mat& image, TimeUs t_capture_us,
                                   const std::optional<Eigen::Isometry3d>& X_WC,
                                   PoseEstimatorState* state) {
  const DetectStatus status = detector_.Detect(image, &detections_);
  if (!status.ok) {
    ++state->images;
    return Unavailable{t_capture_us, UnavailableReason::kDetectorFailure, status.message, {}};
  }
  return estimator_.Estimate(detections_, t_capture_us, X_WC, state);
}

}  // namespace vfg::cam
