#include "cosim/roi_planner.h"

#include <algorithm>
#include <cmath>

#include "camera/tag_family.h"
#include "control/virtual_frame.h"

namespace vfg::cosim {
namespace {

Eigen::Vector3d CentreOf(const std::vector<Eigen::Isometry3d>& X_WT) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const Eigen::Isometry3d& X : X_WT) c += X.translation();
  return c / static_cast<double>(X_WT.size());
}

// [lo, hi) widened to multiples of `grid` and clamped to [0, size).
std::pair<int, int> GridSpan(double lo, double hi, int grid, int size) {
  const int first = std::max(0, static_cast<int>(std::floor(lo / grid)) * grid);
  const int end = std::min(size, static_cast<int>(std::ceil(hi / grid)) * grid);
  return {first, end};
}

}  // namespace

RoiPlanner::RoiPlanner(const RoiOptions& options, const cam::CameraConfig& camera,
                       const cam::TagLayout& tags, bool enabled, int grid_px)
    : options_(options),
      k_(camera.intrinsics),
      enabled_(enabled && options.mode == RoiMode::kAuto && camera.distortion.IsZero()),
      grid_px_(std::max(1, grid_px)) {
  for (const cam::TagPlacement& t : tags.tags) {
    // The white border's corners: the detector needs the white ring around the black square.
    std::array<Eigen::Vector3d, 4> corners =
        cam::TagCornersInTag(t.size_m * cam::TagTotalWidthCells() / cam::TagBlackWidthCells());
    for (Eigen::Vector3d& c : corners) c = t.X_OT * c;
    tag_corners_O_.push_back(corners);
    // Printed on the tag frame's -z side (the renderer's tag quad faces -z_T).
    tag_front_O_.push_back(-t.X_OT.linear().col(2));
  }
}

void RoiPlanner::BeginCapture(std::int64_t frame) {
  box_ = cv::Rect2d();
  if (!enabled_)
    verdict_ = CaptureExtent::kOff;
  else if (!X_WO_)
    verdict_ = CaptureExtent::kNoMeasurement;
  else if (frame % options_.full_frame_every == 0)
    verdict_ = CaptureExtent::kPeriodicCheck;
  else
    verdict_ = CaptureExtent::kRegion;
}

void RoiPlanner::AddSubframe(const Eigen::Isometry3d& X_WC,
                             const std::vector<Eigen::Isometry3d>& X_WT) {
  if (verdict_ != CaptureExtent::kRegion) return;
  const cv::Rect2d tags = PredictedTags(X_WC, X_WT);
  if (tags.empty()) {
    verdict_ = CaptureExtent::kNoTagPredicted;
    return;
  }
  box_ = box_.empty() ? tags : (box_ | tags);
}

CapturePlan RoiPlanner::Plan() const {
  if (verdict_ != CaptureExtent::kRegion) return {verdict_, std::nullopt};
  const double m = options_.margin_px;
  const auto [x0, x1] = GridSpan(box_.x - m, box_.x + box_.width + m, grid_px_, k_.width);
  const auto [y0, y1] = GridSpan(box_.y - m, box_.y + box_.height + m, grid_px_, k_.height);
  if (x1 <= x0 || y1 <= y0) return {CaptureExtent::kNoTagPredicted, std::nullopt};
  const cv::Rect region(x0, y0, x1 - x0, y1 - y0);
  if (region.area() > options_.max_area_fraction * k_.width * k_.height)
    return {CaptureExtent::kRegionTooLarge, std::nullopt};
  return {CaptureExtent::kRegion, region};
}

void RoiPlanner::Remember(const std::optional<Eigen::Isometry3d>& X_WO,
                          const std::vector<Eigen::Isometry3d>& X_WT) {
  X_WO_ = X_WO;
  if (X_WO) X_WT_then_ = X_WT;
}

cv::Rect2d RoiPlanner::PredictedTags(const Eigen::Isometry3d& X_WC,
                                     const std::vector<Eigen::Isometry3d>& X_WT) const {
  // The object carried rigidly with the fingertips' frame since the measurement.
  Eigen::Vector3d displacement;
  Eigen::Matrix3d rotation;
  control::VirtualFrameMotion(control::VirtualFrameKind::kFingertipPositions, {X_WT_then_}, X_WT,
                              &displacement, &rotation);
  const Eigen::Vector3d c_then = CentreOf(X_WT_then_);
  Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
  motion.linear() = rotation;
  motion.translation() = c_then + displacement - rotation * c_then;
  const Eigen::Isometry3d X_CO = X_WC.inverse() * motion * *X_WO_;

  double u0 = INFINITY, v0 = INFINITY, u1 = -INFINITY, v1 = -INFINITY;
  for (std::size_t t = 0; t < tag_corners_O_.size(); ++t) {
    const Eigen::Vector3d centre_C = X_CO * (0.25 * (tag_corners_O_[t][0] + tag_corners_O_[t][1] +
                                                     tag_corners_O_[t][2] + tag_corners_O_[t][3]));
    if ((-centre_C).dot(X_CO.linear() * tag_front_O_[t]) <= 0.0) continue;  // seen from behind
    for (const Eigen::Vector3d& corner_O : tag_corners_O_[t]) {
      const Eigen::Vector3d p = X_CO * corner_O;
      if (p.z() <= 1e-6) return {};  // a tag reaching behind the camera: no pinhole box
      const double u = k_.fx * p.x() / p.z() + k_.cx, v = k_.fy * p.y() / p.z() + k_.cy;
      u0 = std::min(u0, u), u1 = std::max(u1, u), v0 = std::min(v0, v), v1 = std::max(v1, v);
    }
  }
  // Pixel centres at integers: pixel u covers [u - 1/2, u + 1/2).
  const cv::Rect2d image(-0.5, -0.5, k_.width, k_.height);
  if (!(u1 > u0)) return {};
  return cv::Rect2d(u0 - 0.5, v0 - 0.5, u1 - u0 + 1.0, v1 - v0 + 1.0) & image;
}

}  // namespace vfg::cosim
