#pragma once
// Rotation helpers on Eigen types: skew matrices, SO(3) projection, exponential map, angles.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace vfg {

/// Skew-symmetric matrix [v]x such that [v]x w = v x w.
Eigen::Matrix3d Skew(const Eigen::Vector3d& v);

/// Nearest rotation matrix (Frobenius norm) to M, via SVD with det = +1 enforced.
Eigen::Matrix3d ProjectToSO3(const Eigen::Matrix3d& M);

/// Rotation exp([w]x): rotation by |w| radians about w / |w|.
Eigen::Matrix3d ExpSO3(const Eigen::Vector3d& w);

/// Rotation vector (axis * angle, angle in [0, pi]) of R.
Eigen::Vector3d LogSO3(const Eigen::Matrix3d& R);

/// Angle in radians of the relative rotation between A and B (geodesic distance on SO(3)).
double RotationDistance(const Eigen::Matrix3d& A, const Eigen::Matrix3d& B);

/// Rotation from roll, pitch, yaw as in URDF: R = Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Matrix3d RotationFromRpy(const Eigen::Vector3d& rpy);

/// A pose looking from `eye` at `target` with image "up" as close to `up` as possible, in
/// OpenCV's camera frame (z toward the target, x right, y down in the image). Throws vfg::Error
/// when `up` is parallel to the viewing direction.
Eigen::Isometry3d LookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                         const Eigen::Vector3d& up);

/// Whether R is a rotation matrix: orthonormal to `tolerance` (Frobenius) with det +1.
bool IsRotation(const Eigen::Matrix3d& R, double tolerance);

/// Radians to degrees.
inline double Degrees(double radians) { return radians * 57.29577951308232; }

/// Degrees to radians.
inline double Radians(double degrees) { return degrees / 57.29577951308232; }

}  // namespace vfg
