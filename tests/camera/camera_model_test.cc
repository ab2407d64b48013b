#include "camera/camera_model.h"

#include <gtest/gtest.h>

#include "core/config_node.h"

namespace vfg::cam {
namespace {

CameraConfig Parse(const std::string& text) {
  return ParseCameraConfig(ConfigNode::LoadString(text, "cam.yaml"));
}

const char* kMinimal = R"(
intrinsics: {width: 640, height: 480, fx: 600, fy: 600}
mount:
  pose: {position: [1, 0, 1], look_at: [0, 0, 1]}
)";

TEST(CameraModel, DefaultsPrincipalPointToImageCentre) {
  const CameraConfig c = Parse(kMinimal);
  EXPECT_DOUBLE_EQ(c.intrinsics.cx, 319.5);
  EXPECT_DOUBLE_EQ(c.intrinsics.cy, 239.5);
  EXPECT_TRUE(c.distortion.IsZero());
  EXPECT_TRUE(c.mount.link.empty());
}

TEST(CameraModel, LookAtPointsOpticalAxisAtTargetWithImageDownBelowHorizon) {
  const CameraConfig c = Parse(kMinimal);
  const Eigen::Matrix3d R = c.mount.pose.linear();
  EXPECT_NEAR((R.col(2) - Eigen::Vector3d(-1, 0, 0)).norm(), 0.0, 1e-12);  // z toward target
  EXPECT_NEAR((R.col(1) - Eigen::Vector3d(0, 0, -1)).norm(), 0.0, 1e-12);  // y = image down
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
}

TEST(CameraModel, CaptureScheduleIsIntegerMicroseconds) {
  CameraTiming t;
  t.fps = 30.0;
  t.capture_offset_us = 5000;
  EXPECT_EQ(t.CaptureTime(0), 5000);
  EXPECT_EQ(t.CaptureTime(1), 5000 + 33333);
  EXPECT_EQ(t.CaptureTime(3), 5000 + 100000);
  EXPECT_EQ(t.CaptureTime(30000), 5000 + 1000000000);
}

TEST(CameraModel, RejectsImpossibleCameras) {
  EXPECT_THROW(Parse(R"(
intrinsics: {width: 640, height: 480, fx: -1, fy: 600}
mount: {pose: {position: [1, 0, 1], look_at: [0, 0, 1]}}
)"),
               ConfigError);
  EXPECT_THROW(Parse(R"(
intrinsics: {width: 640, height: 480, fx: 600, fy: 600, cx: 900}
mount: {pose: {position: [1, 0, 1], look_at: [0, 0, 1]}}
)"),
               ConfigError);
  EXPECT_THROW(Parse(R"(
intrinsics: {width: 640, height: 480, fx: 600, fy: 600}
mount: {pose: {position: [1, 0, 1], look_at: [1, 0, 1]}}
)"),
               ConfigError);
  EXPECT_THROW(Parse(R"(
intrinsics: {width: 640, height: 480, fx: 600, fy: 600}
clip: {near: 1.0, far: 0.5}
mount: {pose: {position: [1, 0, 1], look_at: [0, 0, 1]}}
)"),
               ConfigError);
}

TEST(CameraModel, UnknownKeyNamesFileLineAndKey) {
  try {
    Parse(R"(
intrinsics: {width: 640, height: 480, fx: 600, fy: 600}
mount: {pose: {position: [1, 0, 1], look_at: [0, 0, 1]}}
timing: {fps: 30, latncy_s: 0.01}
)");
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), "cam.yaml");
    EXPECT_EQ(e.line(), 4);
    EXPECT_EQ(e.key(), "timing.latncy_s");
    EXPECT_NE(std::string(e.what()).find("unknown key"), std::string::npos);
  }
}

}  // namespace
}  // namespace vfg::cam
