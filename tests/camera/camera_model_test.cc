#include "camera/camera_model.h"

#include <gtest/gtest.h>

#include "core/config_node.h"
#include "core/field_json.h"

namespace vfg::cam {
namespace {

CameraConfig Parse(const std::string& text) {
  return ReadFieldsOver(ConfigNode::LoadString(text, "cam.yaml"), CameraConfig{});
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

// The echo gives clip in the form it is read, and the mount's pose resolved; reading the echo's
// clip and pose (as a rotation) back gives the same camera.
TEST(CameraModel, EchoReadsBackToTheSameClipAndMount) {
  const CameraConfig c = Parse(std::string(kMinimal) + "clip: {near: 0.2, far: 7.5}\n");
  const nlohmann::json j = FieldsToJson(c);
  EXPECT_EQ(j["clip"].dump(), R"({"far":7.5,"near":0.2})");
  const nlohmann::json& m = j["mount"];
  const CameraConfig back = Parse(fmt::format(
      "intrinsics: {{width: 640, height: 480, fx: 600, fy: 600}}\nclip: {}\n"
      "mount: {{link: '{}', pose: {{position: {}, rotation: {}}}}}\n",
      j["clip"].dump(), m["link"].get<std::string>(), m["position"].dump(), m["rotation"].dump()));
  EXPECT_EQ(back.clip.near_m, 0.2);
  EXPECT_EQ(back.clip.far_m, 7.5);
  EXPECT_TRUE(back.mount.pose.isApprox(c.mount.pose, 1e-15));
}

// A scenario's mount read over a camera file's keeps the file's link unless it gives one; its
// pose is required.
TEST(CameraModel, MountReadOverAFileKeepsItsLink) {
  CameraMount file;
  file.link = "palm";
  const CameraMount moved = ReadFieldsOver(
      ConfigNode::LoadString("pose: {position: [0, 0, 1], look_at: [1, 0, 1]}\n", "s.yaml"), file);
  EXPECT_EQ(moved.link, "palm");
  EXPECT_EQ(moved.pose.translation(), Eigen::Vector3d(0, 0, 1));
  EXPECT_THROW(ReadFieldsOver(ConfigNode::LoadString("link: hand\n", "s.yaml"), file), ConfigError);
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
