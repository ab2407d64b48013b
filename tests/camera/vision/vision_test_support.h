#pragma once
// Helpers shared by the vision tests: cameras, poses, a one-tag layout, pose errors, verified
// detections.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <vector>

#include "camera/camera_model.h"
#include "camera/tag_layout.h"
#include "camera/vision/tag_detector.h"
#include "camera/vision/tag_verifier.h"
#include "core/rotation.h"

namespace vfg::cam::testing {

/// The detections of `image`, verified, as VisionPipeline hands them to the estimator.
inline std::vector<TagDetection> DetectVerified(const cv::Mat& image, const CameraConfig& camera) {
  TagDetector detector(DetectorConfig{});
  std::vector<TagDetection> found;
  EXPECT_TRUE(detector.Detect(image, &found).ok);
  const TagEdgeVerifier verifier(camera);
  for (TagDetection& d : found) verifier.Verify(image, &d);
  return found;
}

/// The project's default camera model: 640 x 480, fx = fy = 600, principal point at the centre.
inline CameraConfig DefaultCamera() { return CameraConfig{}; }

/// The same camera with moderate barrel distortion (about 9 px at the image corners).
inline CameraConfig DistortedCamera() {
  CameraConfig c;
  c.distortion.k1 = -0.12;
  c.distortion.k2 = 0.05;
  c.distortion.p1 = 0.0008;
  c.distortion.p2 = -0.0005;
  return c;
}

inline Eigen::Isometry3d Pose(const Eigen::Vector3d& p, const Eigen::Vector3d& rotation_vector) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = ExpSO3(rotation_vector);
  X.translation() = p;
  return X;
}

/// An object that is one tag: the object frame is the tag frame (X_OT = identity).
inline TagLayout SingleTagLayout(int id, double size_m) {
  TagLayout layout;
  TagPlacement t;
  t.id = id;
  t.face = "front";
  t.size_m = size_m;
  layout.tags.push_back(t);
  return layout;
}

/// The prism's tag layout from assets/.
inline TagLayout PrismLayout() {
  return LoadTagLayout(std::filesystem::path(VFGRASP_SOURCE_ROOT) / "assets" / "prism_tags.yaml");
}

/// Prism poses 0.8 to 1.4 m away that show at least two tags: the prism axis (y_O) across the
/// image, turned about it so that each face in turn looks at the camera, tilted and rolled.
inline std::vector<Eigen::Isometry3d> PrismPoses() {
  std::vector<Eigen::Isometry3d> poses;
  for (const double z : {0.8, 1.1, 1.4}) {
    for (int k = 0; k < 6; ++k) {
      const Eigen::Matrix3d R = ExpSO3(Eigen::Vector3d(0, 0, M_PI / 2 + 0.2 * (k - 2))) *
                                ExpSO3(Eigen::Vector3d(0, M_PI / 3 * k + 0.3, 0)) *
                                ExpSO3(Eigen::Vector3d(0.35, 0, 0));
      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
      X.linear() = R;
      X.translation() = Eigen::Vector3d(0.04 * (k - 3), 0.03 * (k % 3 - 1), z);
      poses.push_back(X);
    }
  }
  return poses;
}

/// Translation error [mm] and rotation error [deg] of `estimate` against `truth`.
inline double TranslationErrorMm(const Eigen::Isometry3d& estimate,
                                 const Eigen::Isometry3d& truth) {
  return 1000.0 * (estimate.translation() - truth.translation()).norm();
}
inline double RotationErrorDeg(const Eigen::Isometry3d& estimate, const Eigen::Isometry3d& truth) {
  return Degrees(RotationDistance(estimate.linear(), truth.linear()));
}

}  // namespace vfg::cam::testing
