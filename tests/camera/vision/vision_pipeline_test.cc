#include "camera/vision/vision_pipeline.h"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "support/temp_dirs.h"
#include "synthetic_scene.h"
#include "vision_test_support.h"

namespace vfg::cam::testing {
namespace {

TEST(VisionPipeline, MeasuresThePrismFromAColourImage) {
  const CameraConfig cam = DefaultCamera();
  const SyntheticCamera sc(cam, 4);
  const TagLayout layout = PrismLayout();
  VisionPipeline pipeline(VisionConfig{}, cam, layout);
  const Eigen::Isometry3d X_CO = Pose({0.02, 0.01, 0.9}, {0.0, 0.0, M_PI / 2}) *
                                 Pose({0, 0, 0}, {0.0, 0.5, 0.0}) *
                                 Pose({0, 0, 0}, {0.35, 0.0, 0.0});
  cv::Mat bgr;
  cv::cvtColor(sc.Render(ObjectScene(layout, X_CO)), bgr, cv::COLOR_GRAY2BGR);
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  X_WC.translation() = Eigen::Vector3d(1.0, 2.0, 3.0);
  PoseEstimatorState state;
  const PoseResult r = pipeline.Process(bgr, 123'456, X_WC, &state);
  const ObjectPoseMeasurement* m = Measurement(r);
  ASSERT_NE(m, nullptr) << std::get<Unavailable>(r).detail;
  EXPECT_EQ(m->t_capture_us, 123'456);
  EXPECT_GE(m->tag_ids.size(), 2u);
  EXPECT_LT(TranslationErrorMm(m->X_CO, X_CO), 2.0);
  EXPECT_LT(RotationErrorDeg(m->X_CO, X_CO), 0.3);
  ASSERT_TRUE(m->X_WO.has_value());
  EXPECT_LT(TranslationErrorMm(*m->X_WO, X_WC * X_CO), 2.0);
  EXPECT_EQ(pipeline.detections().size(), m->tag_ids.size() + m->rejected.size());
  for (const TagDetection& d : pipeline.detections()) EXPECT_TRUE(d.edge.verified);
  EXPECT_EQ(state.accepted, 1);

  // Nothing in view: unavailable, and why.
  const cv::Mat blank(480, 640, CV_8UC3, cv::Scalar::all(60));
  const PoseResult none = pipeline.Process(blank, 200'000, X_WC, &state);
  ASSERT_TRUE(std::holds_alternative<Unavailable>(none));
  EXPECT_EQ(std::get<Unavailable>(none).reason, UnavailableReason::kNoTag);
  EXPECT_EQ(state.images, 2);
}

long VirtualMemoryBytes() {
  std::ifstream statm("/proc/self/statm");
  long pages = 0;
  statm >> pages;
  return pages * sysconf(_SC_PAGESIZE);
}

TEST(VisionPipelineDeathTest, DetectorFailureIsReportedAsSuch) {
  // As in the detector's test: the worker threads cannot start; the pipeline says
  // "detector_failure", not "no_tag" (in a child process, because of the address-space cap).
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(
      {
        VisionConfig config;
        config.detector.threads = 32;
        VisionPipeline pipeline(config, DefaultCamera(), SingleTagLayout(1, 0.1));
        const cv::Mat blank(480, 640, CV_8UC1, cv::Scalar(90));
        rlimit cap{};
        getrlimit(RLIMIT_AS, &cap);
        cap.rlim_cur = static_cast<rlim_t>(VirtualMemoryBytes() + (64L << 20));
        setrlimit(RLIMIT_AS, &cap);
        PoseEstimatorState state;
        const PoseResult r = pipeline.Process(blank, 0, std::nullopt, &state);
        const Unavailable* u = std::get_if<Unavailable>(&r);
        std::_Exit(u != nullptr && u->reason == UnavailableReason::kDetectorFailure &&
                           !u->detail.empty() && state.images == 1
                       ? 0
                       : 1);
      },
      ::testing::ExitedWithCode(0), "");
}

TEST(VisionConfig, LoadsAFileAndRejectsBadOnes) {
  const std::filesystem::path dir = vfg::testing::TempPath("vfg_vision_config");
  std::filesystem::create_directories(dir);
  const auto write = [&](const std::string& text) {
    std::ofstream(dir / "vision.yaml") << text;
    return dir / "vision.yaml";
  };
  const VisionConfig c = VisionConfig::LoadFile(write(R"(
detector:
  threads: 2
  decimate: 1
pose:
  min_decision_margin: 35
  consistency: {window_s: 0.3}
)"));
  EXPECT_EQ(c.detector.threads, 2);
  EXPECT_EQ(c.detector.decimate, 1.0);
  EXPECT_EQ(c.pose.min_decision_margin, 35.0);
  EXPECT_EQ(c.pose.consistency.window_s, 0.3);
  EXPECT_EQ(c.pose.max_hamming, PoseEstimatorConfig{}.max_hamming);  // defaults kept
  EXPECT_NO_THROW(VisionConfig::LoadFile(write("{}")));
  EXPECT_THROW(VisionConfig::LoadFile(write("detectors: {threads: 2}\n")), vfg::ConfigError);
  EXPECT_THROW(VisionConfig::LoadFile(write("pose: {min_tag_side_px: 1}\n")), vfg::ConfigError);
  EXPECT_THROW(VisionConfig::LoadFile(write("detector: 3\n")), vfg::ConfigError);
  EXPECT_THROW(VisionConfig::LoadFile(dir / "missing.yaml"), vfg::ConfigError);
  try {
    VisionConfig::LoadFile(
        write("detector:\n  threads: 1\npose:\n  consistency:\n    window_s: -1\n"));
    FAIL();
  } catch (const vfg::ConfigError& e) {
    EXPECT_EQ(e.key(), "pose.consistency.window_s");
    EXPECT_EQ(e.line(), 5);
  }
}

}  // namespace
}  // namespace vfg::cam::testing
