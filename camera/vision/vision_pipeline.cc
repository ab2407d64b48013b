#include "camera/vision/vision_pipeline.h"

#include <fmt/format.h>

#include <chrono>
#include <opencv2/imgproc.hpp>

#include "core/config_file_cache.h"
#include "core/error.h"

namespace vfg::cam {

VisionConfig VisionConfig::LoadFile(const std::filesystem::path& file) {
  return vfg::ConfigFileCache::Memo<VisionConfig>(file, [](const std::filesystem::path& f) {
    return ReadFieldsOver(vfg::ConfigNode::LoadFile(f), VisionConfig{});
  });
}

VisionPipeline::VisionPipeline(const VisionConfig& config, const CameraConfig& camera,
                               const TagLayout& layout)
    : camera_(camera.intrinsics),
      detector_(config.detector),
      verifier_(camera),
      estimator_(config.pose, camera, layout) {
  detections_.reserve(16);
}

PoseResult VisionPipeline::Process(const cv::Mat& image, TimeUs t_capture_us,
                                   const std::optional<Eigen::Isometry3d>& X_WC,
                                   PoseEstimatorState* state, cv::Point origin) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  // One grey image for the detector and the verifier (colour comes in B G R order, as the renderer
  // gives it).
  const cv::Mat* grey = &image;
  if (image.channels() == 3) {
    cv::cvtColor(image, grey_, cv::COLOR_BGR2GRAY);
    grey = &grey_;
  }
  // A region goes onto a flat mid-grey canvas of the whole image's size at its place: the
  // detector then works in the whole image's coordinates, and computes exactly what it would on
  // the whole image for tags well inside the region (vision_pipeline.h).
  const cv::Size whole(camera_.width, camera_.height);
  if (origin != cv::Point() || grey->size() != whole) {
    const cv::Rect region(origin, grey->size());
    if ((region & cv::Rect(cv::Point(), whole)) != region)
      throw vfg::Error(
          fmt::format("vision: a {}x{} region at ({}, {}) is not inside the {}x{} image",
                      region.width, region.height, region.x, region.y, whole.width, whole.height));
    cv::copyMakeBorder(*grey, canvas_, region.y, whole.height - region.y - region.height, region.x,
                       whole.width - region.x - region.width, cv::BORDER_CONSTANT, cv::Scalar(128));
    grey = &canvas_;
  }
  const DetectStatus status = detector_.Detect(*grey, &detections_);
  if (!status.ok) {
    ++state->images;
    detect_s_ = std::chrono::duration<double>(Clock::now() - t0).count();
    pose_s_ = 0.0;
    return Unavailable{t_capture_us, UnavailableReason::kDetectorFailure, status.message, {}};
  }
  if (estimator_.config().verify_edges)
    for (TagDetection& d : detections_) verifier_.Verify(*grey, &d);
  const auto t1 = Clock::now();
  PoseResult result = estimator_.Estimate(detections_, t_capture_us, X_WC, state);
  detect_s_ = std::chrono::duration<double>(t1 - t0).count();
  pose_s_ = std::chrono::duration<double>(Clock::now() - t1).count();
  return result;
}

}  // namespace vfg::cam
