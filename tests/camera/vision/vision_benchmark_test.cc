#include "camera/vision/vision_benchmark.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "synthetic_scene.h"
#include "vision_test_support.h"

namespace vfg::cam::testing {
namespace {

TEST(VisionBenchmark, SmallSweepOnSyntheticImagesWritesTheFields) {
  const CameraConfig cam = DefaultCamera();
  const SyntheticCamera sc(cam, 2);
  const TagLayout layout = PrismLayout();
  int renders = 0;
  const BenchmarkImageSource source = [&](const Eigen::Isometry3d& X_CO) {
    ++renders;
    return sc.Render(ObjectScene(layout, X_CO));
  };
  VisionBenchmarkConfig config;
  config.distances_m = {0.7};
  config.far_distances_m = {2.5};
  config.poses_per_distance = 4;
  config.occluded_fractions = {0.0, 0.5};
  config.occlusion_trials = 2;
  config.robustness_distances_m = {0.8};
  config.noise_sigmas = {0.0, 10.0};
  config.blur_lengths_px = {0.0, 4.0};
  config.degradation_trials = 2;
  std::vector<std::string> progress;
  const VisionBenchmarkResult r =
      RunVisionBenchmark(config, VisionConfig{}, cam, layout, source,
                         [&](const std::string& line) { progress.push_back(line); });
  EXPECT_FALSE(progress.empty());
  EXPECT_GE(renders, 4 + 4 + 2 + 2);  // clean, far, pool, border trials

  EXPECT_EQ(r.clean.images, 4);
  EXPECT_GE(r.clean.accepted, 3);
  EXPECT_LT(r.clean.median_translation_mm, 2.0);
  EXPECT_LT(r.clean.median_rotation_deg, 0.5);
  EXPECT_EQ(r.clean.false_accepts, 0);
  EXPECT_EQ(r.timed_calls, 4);
  EXPECT_GT(r.median_detect_and_pose_ms, 0.0);
  EXPECT_LE(r.median_detect_and_pose_ms, r.median_first_call_ms);  // fastest of each, by design
  EXPECT_EQ(r.occlusion.size(), 3u * 2u);  // card, disc, border x 2 fractions
  EXPECT_EQ(r.false_accept_rate, 0.0);
  EXPECT_EQ(r.noise.size(), 2u);
  EXPECT_EQ(r.blur.size(), 2u);
  int size_tags = 0;
  for (const SizeBin& b : r.detection_vs_size) size_tags += b.tags;
  EXPECT_GT(size_tags, 0);

  const nlohmann::json j = ToJson(r);
  for (const char* key :
       {"median_translation_error_mm", "p95_translation_error_mm", "median_rotation_error_deg",
        "p95_rotation_error_deg", "false_accept_rate", "median_detect_and_pose_ms",
        "detection_vs_tag_size", "occlusion", "noise", "blur", "per_distance"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_TRUE(j["false_accept_rate"].is_number());
}

TEST(VisionBenchmark, WrongImageSizeIsAnError) {
  const TagLayout layout = PrismLayout();
  VisionBenchmarkConfig config;
  config.distances_m = {0.7};
  config.poses_per_distance = 1;
  const BenchmarkImageSource tiny = [](const Eigen::Isometry3d&) {
    return cv::Mat(10, 10, CV_8UC1, cv::Scalar(0));
  };
  EXPECT_THROW(RunVisionBenchmark(config, VisionConfig{}, DefaultCamera(), layout, tiny),
               vfg::Error);
  VisionBenchmarkConfig bad = config;
  bad.occluded_fractions = {0.0, 1.0};
  EXPECT_THROW(bad.Validate(), vfg::Error);
  bad = config;
  bad.robustness_distances_m.clear();
  EXPECT_THROW(RunVisionBenchmark(bad, VisionConfig{}, DefaultCamera(), layout, tiny), vfg::Error);
}

// Tags that never look large enough for the robustness sweeps at their distances (12 mm at
// 1.2 m: about 7 px) used to send BuildPool into a search that never ended (issue 24); it stops
// after a bounded number of poses and says what to change.
TEST(VisionBenchmark, TagsTooSmallForTheRobustnessPosesAreAnErrorNotAnEndlessSearch) {
  const CameraConfig cam = DefaultCamera();
  const SyntheticCamera sc(cam, 2);
  TagLayout layout = PrismLayout();
  for (TagPlacement& t : layout.tags) t.size_m = 0.012;
  const BenchmarkImageSource source = [&](const Eigen::Isometry3d& X_CO) {
    return sc.Render(ObjectScene(layout, X_CO));
  };
  VisionBenchmarkConfig config;
  config.distances_m = {0.7};
  config.far_distances_m = {2.5};
  config.poses_per_distance = 1;
  config.robustness_distances_m = {1.2};
  try {
    RunVisionBenchmark(config, VisionConfig{}, cam, layout, source);
    ADD_FAILURE() << "no error";
  } catch (const vfg::Error& e) {
    const std::string what = e.what();
    for (const char* needle : {"at 1.2 m", "at least 20 px", "--tags", "--camera"})
      EXPECT_NE(what.find(needle), std::string::npos) << needle << " not in: " << what;
  }
}

TEST(ImageDegradation, NoiseIsSeededAndHasTheRightSpread) {
  const cv::Mat flat(200, 200, CV_8UC1, cv::Scalar(128));
  const cv::Mat a = AddPixelNoise(flat, 10.0, 3), b = AddPixelNoise(flat, 10.0, 3);
  const cv::Mat c = AddPixelNoise(flat, 10.0, 4);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a, c, cv::NORM_INF), 0.0);
  cv::Scalar mean, stddev;
  cv::meanStdDev(a, mean, stddev);
  EXPECT_NEAR(mean[0], 128.0, 0.5);
  EXPECT_NEAR(stddev[0], 10.0, 0.3);
  EXPECT_EQ(cv::norm(AddPixelNoise(flat, 0.0, 1), flat, cv::NORM_INF), 0.0);
}

TEST(ImageDegradation, MotionBlurSpreadsAStepOverItsLength) {
  // A vertical step blurred horizontally by 8 px ramps over 8 px; blurred vertically, unchanged.
  cv::Mat step(60, 60, CV_8UC1, cv::Scalar(0));
  step.colRange(30, 60).setTo(200);
  const cv::Mat h = AddMotionBlur(step, 8.0, 0.0), v = AddMotionBlur(step, 8.0, M_PI / 2);
  EXPECT_EQ(h.at<uchar>(30, 24), 0);
  EXPECT_NEAR(h.at<uchar>(30, 29), 100.0 - 200.0 / 8.0 * 0.5, 15.0);
  EXPECT_NEAR(h.at<uchar>(30, 30), 100.0 + 200.0 / 8.0 * 0.5, 15.0);
  EXPECT_EQ(h.at<uchar>(30, 35), 200);
  EXPECT_EQ(cv::norm(v, step, cv::NORM_INF), 0.0);
  EXPECT_NEAR(cv::mean(h)[0], cv::mean(step)[0], 0.5);  // light is conserved
}

}  // namespace
}  // namespace vfg::cam::testing
