#include "camera/camera_model.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>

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

Eigen::Isometry3d LookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                         const Eigen::Vector3d& up) {
  const Eigen::Vector3d z = (target - eye).normalized();
  Eigen::Vector3d x = z.cross(up);
  if (x.norm() < 1e-9) throw vfg::Error("LookAt: 'up' is parallel to the viewing direction");
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);  // image down
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  X_WC.linear().col(0) = x;
  X_WC.linear().col(1) = y;
  X_WC.linear().col(2) = z;
  X_WC.translation() = eye;
  return X_WC;
}

namespace {

Eigen::Isometry3d ParsePose(const vfg::ConfigNode& pose) {
  // Either position + look_at (+ up), or position + rotation (3x3, columns = camera axes in
  // parent).
  const Eigen::Vector3d position = pose.Get<Eigen::Vector3d>("position");
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  if (pose.Has("look_at")) {
    pose.Require(!pose.Has("rotation"), "rotation",
                 "give either 'look_at' or 'rotation', not both");
    const Eigen::Vector3d target = pose.Get<Eigen::Vector3d>("look_at");
    const Eigen::Vector3d up = pose.Get<Eigen::Vector3d>("up", Eigen::Vector3d(0, 0, 1));
    pose.Require((target - position).norm() > 1e-9, "look_at", "must differ from 'position'");
    pose.Require(((target - position).normalized().cross(up.normalized())).norm() > 1e-6, "up",
                 "must not be parallel to the viewing direction");
    X = LookAt(position, target, up);
  } else {
    const Eigen::Matrix3d R = pose.Get<Eigen::Matrix3d>("rotation");
    pose.Require(
        (R.transpose() * R - Eigen::Matrix3d::Identity()).norm() < 1e-6 && R.determinant() > 0.0,
        "rotation", "must be a rotation matrix (orthonormal, det +1)");
    X.linear() = R;
    X.translation() = position;
  }
  pose.Finish();
  return X;
}

}  // namespace

void Intrinsics::Check(FieldChecker& c) const {
  c.Require(cx >= 0.0 && cx <= width - 1, "cx", "principal point must lie inside the image");
  c.Require(cy >= 0.0 && cy <= height - 1, "cy", "principal point must lie inside the image");
}

void CameraTiming::Check(FieldChecker& c) const {
  c.Require(UsToSeconds(exposure_us) < 1.0 / fps, "exposure_s",
            "must be >= 0 and shorter than one frame period");
}

void CameraConfig::Check(FieldChecker& c) const {
  c.Require(near_m > 0.0, "clip.near", "must be > 0 m");
  c.Require(far_m > near_m, "clip.far", "must be greater than 'near'");
  c.Require(realism.blur_subframes == 1 || timing.exposure_us > 0, "realism.blur_subframes",
            "blur_subframes > 1 needs timing.exposure_s > 0");
}

void CameraConfig::Validate() const { ValidateFields(*this, "camera"); }

namespace {

Intrinsics ParseIntrinsics(const vfg::ConfigNode& in) {
  Intrinsics k;
  k.cx = k.cy = std::numeric_limits<double>::quiet_NaN();  // absent: the image centre
  ReadListedFields(in, k);
  if (std::isnan(k.cx)) k.cx = (k.width - 1) * 0.5;
  if (std::isnan(k.cy)) k.cy = (k.height - 1) * 0.5;
  CheckFieldsAt(in, k);
  in.Finish();
  return k;
}

}  // namespace

CameraConfig ParseCameraConfig(const vfg::ConfigNode& node) {
  // The field list's sections one by one: intrinsics' defaults depend on the image size.
  CameraConfig c;
  c.name = node.Get<std::string>("name", c.name);
  c.intrinsics = ParseIntrinsics(node.Child("intrinsics"));
  if (auto d = node.MaybeChild("distortion")) ReadFields(*d, c.distortion);
  if (auto t = node.MaybeChild("timing")) ReadFields(*t, c.timing);
  if (auto r = node.MaybeChild("realism")) ReadFields(*r, c.realism);
  if (auto clip = node.MaybeChild("clip")) {
    c.near_m = clip->Get<double>("near", c.near_m);
    c.far_m = clip->Get<double>("far", c.far_m);
    clip->Finish();
  }
  c.mount = ParseCameraMount(node.Child("mount"), CameraMount{});
  CheckFieldsAt(node, c);
  node.Finish();
  return c;
}

CameraMount ParseCameraMount(const vfg::ConfigNode& node, const CameraMount& base) {
  CameraMount mount;
  mount.link = node.Get<std::string>("link", base.link);
  mount.pose = ParsePose(node.Child("pose"));
  node.Finish();
  return mount;
}

CameraConfig LoadCameraConfig(const std::filesystem::path& file) {
  return vfg::ConfigFileCache::Memo<CameraConfig>(file, [](const std::filesystem::path& f) {
    return ParseCameraConfig(vfg::ConfigNode::LoadFile(f));
  });
}

}  // namespace vfg::cam
