#include "camera/camera_model.h"

#include <fmt/format.h>

#include <cmath>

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

CameraConfig ParseCameraConfig(const vfg::ConfigNode& node) {
  CameraConfig c;
  c.name = node.Get<std::string>("name", c.name);

  const vfg::ConfigNode in = node.Child("intrinsics");
  Intrinsics& k = c.intrinsics;
  k.width = in.Get<int>("width");
  k.height = in.Get<int>("height");
  in.Require(k.width >= 16 && k.width <= 8192, "width", "must be in [16, 8192] pixels");
  in.Require(k.height >= 16 && k.height <= 8192, "height", "must be in [16, 8192] pixels");
  k.fx = in.Get<double>("fx");
  k.fy = in.Get<double>("fy");
  in.Require(k.fx > 0.0, "fx", fmt::format("must be > 0, got {}", FormatNumber(k.fx)));
  in.Require(k.fy > 0.0, "fy", fmt::format("must be > 0, got {}", FormatNumber(k.fy)));
  k.cx = in.Get<double>("cx", (k.width - 1) * 0.5);
  k.cy = in.Get<double>("cy", (k.height - 1) * 0.5);
  in.Require(k.cx >= 0.0 && k.cx <= k.width - 1, "cx", "principal point must lie inside the image");
  in.Require(k.cy >= 0.0 && k.cy <= k.height - 1, "cy",
             "principal point must lie inside the image");
  in.Finish();

  if (auto d = node.MaybeChild("distortion")) {
    c.distortion.k1 = d->Get<double>("k1", 0.0);
    c.distortion.k2 = d->Get<double>("k2", 0.0);
    c.distortion.p1 = d->Get<double>("p1", 0.0);
    c.distortion.p2 = d->Get<double>("p2", 0.0);
    c.distortion.k3 = d->Get<double>("k3", 0.0);
    d->Finish();
  }

  if (auto clip = node.MaybeChild("clip")) {
    c.near_m = clip->Get<double>("near", c.near_m);
    c.far_m = clip->Get<double>("far", c.far_m);
    clip->Require(c.near_m > 0.0, "near", "must be > 0 m");
    clip->Require(c.far_m > c.near_m, "far", "must be greater than 'near'");
    clip->Finish();
  }

  c.mount = ParseCameraMount(node.Child("mount"), CameraMount{});

  if (auto t = node.MaybeChild("timing")) c.timing = ParseCameraTiming(*t, c.timing);
  if (auto r = node.MaybeChild("realism"))
    c.realism = ParseImageRealism(*r, c.realism, c.timing.exposure_us);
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

CameraTiming ParseCameraTiming(const vfg::ConfigNode& t, const CameraTiming& base) {
  CameraTiming timing = base;
  timing.fps = t.Get<double>("fps", timing.fps);
  t.Require(timing.fps > 0.0 && timing.fps <= 1000.0, "fps", "must be in (0, 1000]");
  const double offset =
      t.GetSeconds("capture_offset_s", UsToSeconds(timing.capture_offset_us), 0.0);
  const double latency = t.GetSeconds("latency_s", UsToSeconds(timing.latency_us), 0.0);
  const double exposure = t.GetSeconds("exposure_s", UsToSeconds(timing.exposure_us), 0.0);
  t.Require(exposure >= 0.0 && exposure < 1.0 / timing.fps, "exposure_s",
            "must be >= 0 and shorter than one frame period");
  timing.capture_offset_us = SecondsToUs(offset);
  timing.latency_us = SecondsToUs(latency);
  timing.exposure_us = SecondsToUs(exposure);
  t.Finish();
  return timing;
}

ImageRealism ParseImageRealism(const vfg::ConfigNode& r, const ImageRealism& base,
                               TimeUs exposure_us) {
  ImageRealism realism = base;
  realism.noise_sigma = r.Get<double>("noise_sigma", realism.noise_sigma);
  r.Require(realism.noise_sigma >= 0.0 && realism.noise_sigma <= 128.0, "noise_sigma",
            "must be in [0, 128] grey levels");
  realism.blur_subframes = r.Get<int>("blur_subframes", realism.blur_subframes);
  r.Require(realism.blur_subframes >= 1 && realism.blur_subframes <= 64, "blur_subframes",
            "must be in [1, 64]");
  realism.seed = static_cast<std::uint64_t>(
      r.Get<std::int64_t>("seed", static_cast<std::int64_t>(realism.seed)));
  r.Require(realism.blur_subframes == 1 || exposure_us > 0, "blur_subframes",
            "blur_subframes > 1 needs timing.exposure_s > 0");
  r.Finish();
  return realism;
}

CameraConfig LoadCameraConfig(const std::filesystem::path& file) {
  return ParseCameraConfig(vfg::ConfigNode::LoadFile(file));
}

}  // namespace vfg::cam
