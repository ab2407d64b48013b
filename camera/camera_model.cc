#include "camera/camera_model.h"

#include <fmt/format.h>

#include <cmath>

#include "core/config_file_cache.h"
#include "core/rotation.h"

namespace vfg::cam {

Eigen::Matrix3d Intrinsics::K() const {
  Eigen::Matrix3d K;
  K << fx, 0.0, cx, 0.0, fy, cy, 0.0, 0.0, 1.0;
  return K;
}

Eigen::Matrix<double, 5, 1> Distortion::Coefficients() const {
  Eigen::Matrix<double, 5, 1> d;
  d << k1, k2, p1, p2, k3;
  return d;
}

TimeUs CameraTiming::CaptureTime(std::int64_t i) const {
  // Integer arithmetic where possible so that schedules never drift.
  return capture_offset_us + static_cast<TimeUs>(std::llround(static_cast<double>(i) * 1e6 / fps));
}

void Intrinsics::Complete(const vfg::ConfigNode& given) {
  if (!given.Has("cx")) cx = (width - 1) * 0.5;
  if (!given.Has("cy")) cy = (height - 1) * 0.5;
}

void Intrinsics::Check(FieldChecker& c) const {
  c.Require(cx >= 0.0 && cx <= width - 1, "cx", "principal point must lie inside the image");
  c.Require(cy >= 0.0 && cy <= height - 1, "cy", "principal point must lie inside the image");
}

void CameraTiming::Check(FieldChecker& c) const {
  c.Require(UsToSeconds(exposure_us) < 1.0 / fps, "exposure_s",
            "must be >= 0 and shorter than one frame period");
}

void ClipPlanes::Check(FieldChecker& c) const {
  c.Require(far_m > near_m, "far", "must be greater than 'near'");
}

void CameraConfig::Check(FieldChecker& c) const {
  c.Require(realism.blur_subframes == 1 || timing.exposure_us > 0, "realism.blur_subframes",
            "blur_subframes > 1 needs timing.exposure_s > 0");
}

void CameraConfig::Validate() const { ValidateFields(*this, "camera"); }

CameraConfig LoadCameraConfig(const std::filesystem::path& file) {
  return vfg::ConfigFileCache::Memo<CameraConfig>(file, [](const std::filesystem::path& f) {
    return ReadFieldsOver(vfg::ConfigNode::LoadFile(f), CameraConfig{});
  });
}

}  // namespace vfg::cam
