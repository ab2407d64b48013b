// The AprilTag estimator: detector, edge verification and PnP pose (camera/vision).

#include "cosim/estimator.h"

namespace vfg::cosim {
namespace {

class AprilTagEstimator final : public Estimator {
 public:
  explicit AprilTagEstimator(const EstimatorContext& c)
      : pipeline_(c.vision, c.setup.camera, c.setup.tags),
        tile_px_(c.vision.detector.ThresholdTilePx()) {}

  Estimate Process(const CapturedFrame& frame) override {
    Estimate e;
    e.result = pipeline_.Process(frame.image.rgb, frame.t_capture_us, frame.X_WC, &state_,
                                 frame.image.region.tl());
    e.detections = pipeline_.detections();
    e.detect_s = pipeline_.last_detect_seconds();
    e.pose_s = pipeline_.last_pose_seconds();
    return e;
  }

  // Any region (the pipeline places it on a canvas of the whole image, vision_pipeline.h),
  // aligned to the threshold tiles so that only the tiles along its edge see the canvas.
  std::optional<int> RegionGridPx() const override { return tile_px_; }

 private:
  cam::VisionPipeline pipeline_;
  cam::PoseEstimatorState state_;
  int tile_px_;
};

}  // namespace

EstimatorEntry AprilTagEstimatorEntry() {
  return {"apriltag", "AprilTag detection, edge verification and PnP on the rendered image",
          [](const EstimatorContext& c) { return std::make_unique<AprilTagEstimator>(c); }, true,
          true};
}

}  // namespace vfg::cosim
