#include "camera/render/projection.h"

#include <gtest/gtest.h>

namespace vfg::cam {
namespace {

// GL's window coordinates of a camera-frame point: clip -> NDC -> viewport [0, W] x [0, H].
Eigen::Vector3d Window(const Eigen::Matrix4d& M, const Intrinsics& k, const Eigen::Vector3d& p) {
  const Eigen::Vector4d clip = M * p.homogeneous();
  const Eigen::Vector3d ndc = clip.head<3>() / clip.w();
  return {(ndc.x() + 1.0) * 0.5 * k.width, (ndc.y() + 1.0) * 0.5 * k.height, ndc.z()};
}

TEST(Projection, GlPixelCentresAreOpenCvPixels) {
  Intrinsics k;
  k.width = 640;
  k.height = 480;
  k.fx = 612.5;
  k.fy = 598.25;
  k.cx = 317.3;
  k.cy = 244.9;
  const Eigen::Matrix4d M = GlClipFromCamera(k, 0.1, 12.0);
  for (const Eigen::Vector3d& p :
       {Eigen::Vector3d(0.0, 0.0, 1.0), Eigen::Vector3d(0.3, -0.2, 1.7),
        Eigen::Vector3d(-0.9, 0.7, 3.1), Eigen::Vector3d(0.01, 0.02, 0.15)}) {
    const Eigen::Vector3d w = Window(M, k, p);
    // GL samples pixel i at window coordinate i + 0.5; OpenCV puts pixel i at u = i. Window row
    // 0 (read back first) is image row 0, so v is not mirrored.
    EXPECT_NEAR(w.x() - 0.5, k.fx * p.x() / p.z() + k.cx, 1e-9);
    EXPECT_NEAR(w.y() - 0.5, k.fy * p.y() / p.z() + k.cy, 1e-9);
  }
  // Depth range: near -> -1, far -> +1.
  EXPECT_NEAR(Window(M, k, {0.0, 0.0, 0.1}).z(), -1.0, 1e-12);
  EXPECT_NEAR(Window(M, k, {0.0, 0.0, 12.0}).z(), 1.0, 1e-12);
}

TEST(Projection, CounterClockwiseFromOutsideIsClockwiseOnScreen) {
  Intrinsics k;
  const Eigen::Matrix4d M = GlClipFromCamera(k, 0.1, 10.0);
  // A triangle facing the camera (normal -z), counter-clockwise around its normal.
  const Eigen::Vector3d a(0, 0, 2), b(0, 0.1, 2), c(0.1, 0.1, 2);
  ASSERT_LT((b - a).cross(c - a).z(), 0.0);
  const Eigen::Vector3d wa = Window(M, k, a), wb = Window(M, k, b), wc = Window(M, k, c);
  // GL's signed area in window coordinates: > 0 is counter-clockwise.
  const double area = (wb.x() - wa.x()) * (wc.y() - wa.y()) - (wc.x() - wa.x()) * (wb.y() - wa.y());
  EXPECT_EQ(area < 0.0, kFrontFacesAreClockwise);
}

}  // namespace
}  // namespace vfg::cam
