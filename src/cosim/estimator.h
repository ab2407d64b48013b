#pragma once
// The estimator interface: one camera frame in, the object's pose or a typed reason why not out.
// The camera rig calls the scenario's estimator on every completed capture; its result then goes
// through the camera's latency and the availability rules like any measurement. Estimators are
// registered by name; a scenario picks one with `estimation.estimator` (default: apriltag).
//
// Built in:
//   apriltag  the AprilTag detector + edge verification + PnP pose (camera/vision)
//   oracle    the true object pose at mid-exposure (the camera's timing, no vision errors)

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "camera/render/renderer.h"
#include "camera/vision/vision_pipeline.h"
#include "cosim/camera_setup.h"
#include "cosim/roi_planner.h"

namespace vfg::cosim {

/// One completed capture (for estimators, videos and datasets).
struct CapturedFrame {
  int camera = 0;  ///< the camera's index in the scenario's rig
  std::int64_t index = -1;
  TimeUs t_capture_us = 0;
  /// rgb as the detector saw it (noise, blur, distortion applied): the whole image, or only the
  /// region of interest (image.region) when the estimator accepts regions (estimation.roi).
  cam::RenderedFrame image;
  CaptureExtent extent = CaptureExtent::kOff;  ///< a region, or why the whole image
  double gain = 1.0;  ///< the auto-exposure gain applied to the image (1: none)
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();       ///< at mid-exposure
  Eigen::Isometry3d X_WO_true = Eigen::Isometry3d::Identity();  ///< at mid-exposure
  cam::PoseResult result;
  std::vector<cam::TagDetection> detections;
};

/// What an estimator returns for one frame.
struct Estimate {
  cam::PoseResult result;                     ///< the pose, or Unavailable with its reason
  std::vector<cam::TagDetection> detections;  ///< tags found (for overlays; may stay empty)
  double detect_s = 0.0, pose_s = 0.0;        ///< wall time of its stages [s]
};

class Estimator {
 public:
  virtual ~Estimator() = default;
  /// The object's pose in `frame`: its image, index, capture time and camera pose X_WC, and the
  /// simulation's true X_WO_true (for oracles and tests); `result` and `detections` still hold
  /// the previous frame's. May keep state between frames.
  virtual Estimate Process(const CapturedFrame& frame) = 0;
  /// Whether Process accepts frames that hold only a region of the camera's image
  /// (frame.image.region, the region of interest of estimation.roi), and the pixel grid such
  /// regions must be aligned to; nullopt (the default): this estimator gets whole images only.
  virtual std::optional<int> RegionGridPx() const { return std::nullopt; }
};

/// What an estimator is built from.
struct EstimatorContext {
  const CameraSetup& setup;         ///< camera model, tag layout
  const cam::VisionConfig& vision;  ///< detector and gates (the scenario's estimation.vision)
};

struct EstimatorEntry {
  std::string name;         ///< as `estimation.estimator` names it
  std::string description;  ///< one line
  std::function<std::unique_ptr<Estimator>(const EstimatorContext&)> make;
  /// Its estimators may run on a thread other than the one that made them (one thread at a
  /// time): the camera may then develop captures on a second thread (estimation.overlap_camera).
  bool may_run_on_another_thread = false;
  /// It finds the object by its tags: a scenario whose cameras have `tags: none` is refused at
  /// load (the oracle and plug-in estimators by default need none).
  bool needs_tags = false;
};

/// Adds an estimator, or replaces the one of the same name (throws vfg::Error without a name or
/// factory).
void RegisterEstimator(EstimatorEntry entry);
const EstimatorEntry* FindEstimator(std::string_view name);
/// Every registered name, sorted.
std::vector<std::string> EstimatorNames();
/// The entry named `name` (throws vfg::Error naming the registered ones if unknown).
const EstimatorEntry& EstimatorNamed(std::string_view name);
/// Builds the estimator named `name` (throws vfg::Error naming the registered ones if unknown).
std::unique_ptr<Estimator> MakeEstimator(std::string_view name, const EstimatorContext& context);

/// The built-in estimators (registered in estimator.cc).
EstimatorEntry AprilTagEstimatorEntry();
EstimatorEntry OracleEstimatorEntry();

}  // namespace vfg::cosim
