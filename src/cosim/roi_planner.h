#pragma once
// The camera's region of interest: where in the next image the object's tags will be, predicted
// from proprioception, so that the renderer draws and reads back only that region and the
// detector searches only it (estimation.roi in a scenario).
//
// Prediction: the last valid measurement X_WO (taken at its capture's mid-exposure), carried to
// the new capture by the fingertips' rigid motion since then (the motion of the frame through
// the three fingertip centres: the object moves with a stable grasp). Each tag of the layout
// that faces the camera is projected at the predicted pose, its white border included; the
// region is the bounding box of those corners plus a margin, grown to the estimator's grid (for
// AprilTag its threshold tiles, so that only the tiles along the region's edge differ from the
// whole image's).
//
// The whole image is captured instead whenever the prediction is not trusted or not worth it:
// no valid measurement yet, the previous frame not valid (a loss: search everywhere), every
// `full_frame_every` frames (a check), no predicted tag in view, a region larger than
// `max_area_fraction` of the image, or a camera with lens distortion (regions need a pinhole
// render).

#include <Eigen/Geometry>
#include <cstdint>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "camera/camera_model.h"
#include "camera/tag_layout.h"
#include "core/enum_names.h"
#include "core/field_list.h"

namespace vfg::cosim {

enum class RoiMode {
  kOff,   ///< every capture is the whole image
  kAuto,  ///< a predicted region when the prediction is trusted, else the whole image
};

inline constexpr EnumTable<RoiMode, 2> kRoiModeNames = {
    {{RoiMode::kOff, "off"}, {RoiMode::kAuto, "auto"}}};
constexpr const auto& NamesOf(RoiMode) { return kRoiModeNames; }

/// The scenario's `estimation.roi` section.
struct RoiOptions {
  RoiMode mode = RoiMode::kAuto;
  /// Pixels added around the predicted tags (white border included) on every side [px]: room for
  /// the detector's threshold tiles along the region's edge (8 px at decimate 2; they see the
  /// canvas around the region) and for the prediction's error. Measured on self_occlusion,
  /// whose gates make it the most sensitive: 16 and more give traces identical to whole images,
  /// 4 does not.
  int margin_px = 24;
  /// Every this many frames the whole image is captured whatever the prediction [frames].
  int full_frame_every = 30;
  /// A region larger than this fraction of the image is not worth it: the whole image instead.
  double max_area_fraction = 0.5;

  template <class Self, class V>
  static void Fields(Self& s, V& v) {
    v("mode", s.mode);
    v("margin_px", s.margin_px, Between(0, 10000, "px"));
    v("full_frame_every", s.full_frame_every, Between(1, 1000000).Note("frames"));
    v("max_area_fraction", s.max_area_fraction, AboveUpTo(0, 1));
  }
};

/// Why a capture is of the whole image (or kRegion when it is not).
enum class CaptureExtent {
  kRegion,          ///< the predicted region
  kOff,             ///< regions are off (option, distortion, or the consumer needs whole images)
  kNoMeasurement,   ///< no valid measurement to predict from (start, or the last frame lost it)
  kPeriodicCheck,   ///< every full_frame_every frames
  kNoTagPredicted,  ///< no tag of the layout predicted to face the camera inside the image
  kRegionTooLarge,  ///< the region would exceed max_area_fraction of the image
};

inline constexpr EnumTable<CaptureExtent, 6> kCaptureExtentNames = {
    {{CaptureExtent::kRegion, "region"},
     {CaptureExtent::kOff, "off"},
     {CaptureExtent::kNoMeasurement, "no_measurement"},
     {CaptureExtent::kPeriodicCheck, "periodic_check"},
     {CaptureExtent::kNoTagPredicted, "no_tag_predicted"},
     {CaptureExtent::kRegionTooLarge, "region_too_large"}}};
constexpr const auto& NamesOf(CaptureExtent) { return kCaptureExtentNames; }

/// What to capture for one frame.
struct CapturePlan {
  CaptureExtent extent = CaptureExtent::kOff;
  std::optional<cv::Rect> region;  ///< set for kRegion
};

class RoiPlanner {
 public:
  /// `enabled`: false forces whole images (the consumer needs them). `grid_px`: the detector's
  /// alignment (region origin and size are multiples of it).
  RoiPlanner(const RoiOptions& options, const cam::CameraConfig& camera, const cam::TagLayout& tags,
             bool enabled, int grid_px);

  /// Starts planning capture `frame`.
  void BeginCapture(std::int64_t frame);
  /// Adds one sub-frame of the capture: the camera pose and the fingertip frames then.
  void AddSubframe(const Eigen::Isometry3d& X_WC, const std::vector<Eigen::Isometry3d>& X_WT);
  /// The plan for the capture begun last, from the sub-frames added since.
  CapturePlan Plan() const;
  /// The capture's outcome: a valid measurement's X_WO with the fingertips at its mid-exposure,
  /// or nullopt (the next capture is then of the whole image).
  void Remember(const std::optional<Eigen::Isometry3d>& X_WO,
                const std::vector<Eigen::Isometry3d>& X_WT);

 private:
  // Bounding box [px] of the predicted tags seen from X_WC when the fingertips are at X_WT;
  // empty if no tag is predicted in view.
  cv::Rect2d PredictedTags(const Eigen::Isometry3d& X_WC,
                           const std::vector<Eigen::Isometry3d>& X_WT) const;

  RoiOptions options_;
  cam::Intrinsics k_;
  std::vector<std::array<Eigen::Vector3d, 4>> tag_corners_O_;  // white border's corners
  std::vector<Eigen::Vector3d> tag_front_O_;                   // unit normals toward viewers
  bool enabled_;
  int grid_px_;

  CaptureExtent verdict_ = CaptureExtent::kNoMeasurement;  // before the union, if not kRegion
  cv::Rect2d box_;                                         // union over the sub-frames
  std::optional<Eigen::Isometry3d> X_WO_;                  // last valid measurement
  std::vector<Eigen::Isometry3d> X_WT_then_;               // fingertips at its mid-exposure
};

}  // namespace vfg::cosim
