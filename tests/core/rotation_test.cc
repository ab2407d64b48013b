#include "core/rotation.h"

#include <gtest/gtest.h>

namespace vfg {
namespace {

TEST(Rotation, ProjectToSO3RecoversRotationFromRoundedEntries) {
  // Table 2's R_d, printed to two decimals.
  Eigen::Matrix3d Rd;
  Rd << 0.88, -0.32, -0.34, 0.34, 0.94, 0.00, 0.32, -0.12, 0.94;
  const Eigen::Matrix3d R = ProjectToSO3(Rd);
  EXPECT_NEAR((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
  EXPECT_LT((R - Rd).cwiseAbs().maxCoeff(), 0.01);
}

TEST(Rotation, ProjectToSO3NeverReturnsAReflection) {
  const Eigen::Matrix3d M = Eigen::Vector3d(1, 1, -1).asDiagonal();
  EXPECT_NEAR(ProjectToSO3(M).determinant(), 1.0, 1e-12);
}

TEST(Rotation, ExpLogRoundTripAndDistance) {
  const Eigen::Vector3d w(0.3, -0.2, 0.5);
  const Eigen::Matrix3d R = ExpSO3(w);
  EXPECT_NEAR((LogSO3(R) - w).norm(), 0.0, 1e-12);
  EXPECT_NEAR(RotationDistance(Eigen::Matrix3d::Identity(), R), w.norm(), 1e-12);
  EXPECT_NEAR(RotationDistance(R, R), 0.0, 1e-12);
  // Small angles stay accurate (no acos cancellation).
  EXPECT_NEAR(RotationDistance(Eigen::Matrix3d::Identity(), ExpSO3(Eigen::Vector3d(1e-9, 0, 0))),
              1e-9, 1e-15);
}

TEST(Rotation, SkewIsCrossProduct) {
  const Eigen::Vector3d a(1, 2, 3), b(-4, 5, 0.5);
  EXPECT_NEAR((Skew(a) * b - a.cross(b)).norm(), 0.0, 1e-15);
}

TEST(Rotation, RpyMatchesUrdfConvention) {
  const Eigen::Matrix3d R = RotationFromRpy(Eigen::Vector3d(0, 0, M_PI / 2));
  EXPECT_NEAR((R * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 0.0, 1e-15);
}

}  // namespace
}  // namespace vfg
