#pragma once
// The virtual camera's description: intrinsics and distortion in OpenCV's convention, clip planes,
// mounting, timing and optional image realism. Loaded from a camera YAML file and validated.
//
// Frames: the camera frame C is OpenCV's (x right, y down, z forward, pixel centres at integer
// coordinates). X_WC is the camera's pose in the world; X_LC its pose in a mounting link frame.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "camera/auto_exposure.h"
#include "core/config_node.h"
#include "core/field_list.h"
#include "core/rotation.h"
#include "core/time.h"

namespace vfg::cam {

/// Pinhole intrinsics in pixels (OpenCV convention: u = fx x/z + cx, pixel centres at integers).
struct Intrinsics {
  int width = 640;
  int height = 480;
  double fx = 600.0;
  double fy = 600.0;
  double cx = 319.5;
  double cy = 239.5;

  /// 3x3 camera matrix K.
  Eigen::Matrix3d K() const;

  /// The field list (core/field_list.h); cx, cy default to the image centre.
  template <class Self, class V>
  static void Fields(Self& s, V& v) {
    v("width", s.width, Between(16, 8192, "pixels").Required());
    v("height", s.height, Between(16, 8192, "pixels").Required());
    v("fx", s.fx, Above(0).Required());
    v("fy", s.fy, Above(0).Required());
    v("cx", s.cx);
    v("cy", s.cy);
  }
  /// cx, cy not given: the image centre.
  void Complete(const vfg::ConfigNode& given);
  void Check(FieldChecker& c) const;
};

/// OpenCV radial-tangential distortion (k1, k2, p1, p2, k3). Non-zero coefficients are applied to
/// the rendered image by a remap, so images are distorted exactly as this model says.
struct Distortion {
  double k1 = 0.0, k2 = 0.0, p1 = 0.0, p2 = 0.0, k3 = 0.0;

  bool IsZero() const { return k1 == 0.0 && k2 == 0.0 && p1 == 0.0 && p2 == 0.0 && k3 == 0.0; }
  /// The five coefficients in OpenCV's order.
  Eigen::Matrix<double, 5, 1> Coefficients() const;

  template <class Self, class V>
  static void Fields(Self& s, V& v) {
    v("k1", s.k1);
    v("k2", s.k2);
    v("p1", s.p1);
    v("p2", s.p2);
    v("k3", s.k3);
  }
};

/// The near and far clip planes along the optical axis [m] (`clip: {near, far}`).
struct ClipPlanes {
  double near_m = 0.05;
  double far_m = 10.0;

  template <class Self, class V>
  static void Fields(Self& s, V& v) {
    v("near", s.near_m, Above(0, "m"));
    v("far", s.far_m, Above(0, "m"));  // and > near
  }
  void Check(FieldChecker& c) const;
};

/// Where the camera is: fixed in the world, or riding on a named link with an offset.
struct CameraMount {
  /// Empty: fixed in the world and `pose` is X_WC. Otherwise the link's name and `pose` is X_LC.
  std::string link;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();

  /// `pose` is required (position plus look_at/up or rotation); read over a camera file's mount
  /// (a scenario moving the camera), `link` keeps the file's when not given.
  template <class Self, class V>
  static void Fields(Self& s, V& v) {
    v("link", s.link);
    v("pose", s.pose, NoRule().Required());
  }
};

/// When images are taken and delivered. Capture i happens at offset + i / fps (integer us).
struct CameraTiming {
  double fps = 30.0;
  TimeUs capture_offset_us = 0;
  /// Delay from capture to the measurement being available to the controller.
  TimeUs latency_us = 0;
  /// Exposure time; > 0 with motion blur enabled renders sub-frames across it.
  TimeUs exposure_us = 0;

  /// Time of capture index i.
  TimeUs CaptureTime(std::int64_t i) const;

  /// The field list; times are given in seconds (`*_s`) and kept in microseconds.
  template <class Self, class V>
  static void Fields(Self& s, V& v) {
    v("fps", s.fps, AboveUpTo(0, 1000));
    v.Microseconds("capture_offset_s", s.capture_offset_us, AtLeast(0, "s"));
    v.Microseconds("latency_s", s.latency_us, AtLeast(0, "s"));
    v.Microseconds("exposure_s", s.exposure_us, AtLeast(0, "s"));
  }
  void Check(FieldChecker& c) const;
};

/// Optional image degradations, each seeded from `seed` so runs are reproducible.
struct ImageRealism {
  /// Gaussian pixel noise standard deviation in 8-bit grey levels (0 = off).
  double noise_sigma = 0.0;
  /// Number of sub-frames averaged over the exposure (1 = no motion blur).
  int blur_subframes = 1;
  std::uint64_t seed = 1;
  /// Gain set from the frame before (camera/auto_exposure.h); off by default.
  AutoExposure auto_exposure;

  template <class Self, class V>
  static void Fields(Self& s, V& v) {
    v("noise_sigma", s.noise_sigma, Between(0, 128, "grey levels"));
    v("blur_subframes", s.blur_subframes, Between(1, 64));
    v("seed", s.seed);
    v.Section("auto_exposure", s.auto_exposure);
  }
};

/// A complete camera description.
struct CameraConfig {
  std::string name = "camera";
  Intrinsics intrinsics;
  Distortion distortion;
  ClipPlanes clip;
  CameraMount mount;
  CameraTiming timing;
  ImageRealism realism;

  /// The field list (core/field_list.h): a camera file's keys.
  template <class Self, class V>
  static void Fields(Self& s, V& v) {
    v("name", s.name);
    v.Section("intrinsics", s.intrinsics, true);
    v.Section("distortion", s.distortion);
    v.Section("clip", s.clip);
    v.Section("mount", s.mount, true);
    v.Section("timing", s.timing);
    v.Section("realism", s.realism);
  }
  /// Blur sub-frames only with an exposure.
  void Check(FieldChecker& c) const;
  /// Throws vfg::Error naming the first field out of range (a camera built in code).
  void Validate() const;
};

/// Loads and validates a camera YAML file (fields documented in camera/README.md).
CameraConfig LoadCameraConfig(const std::filesystem::path& file);

/// X_WC looking from `eye` at `target` (core/rotation.h).
using vfg::LookAt;

}  // namespace vfg::cam
