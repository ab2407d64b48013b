#include "camera/vision/tag_detector.h"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <opencv2/imgproc.hpp>
#include <random>

#include "core/error.h"
#include "synthetic_scene.h"
#include "vision_test_support.h"

namespace vfg::cam::testing {
namespace {

// Projected black-square corners of a tag, in TagCornersInTag order (the layout's claim).
std::array<cv::Point2d, 4> ProjectedCorners(const SyntheticCamera& sc,
                                            const Eigen::Isometry3d& X_CT, double size) {
  std::array<cv::Point2d, 4> out;
  const std::array<Eigen::Vector3d, 4> c = TagCornersInTag(size);
  for (int k = 0; k < 4; ++k) out[k] = sc.Project(X_CT * c[k]);
  return out;
}

cv::Mat RenderTag(const SyntheticCamera& sc, int id, double size, const Eigen::Isometry3d& X_CT) {
  SyntheticScene scene;
  AddTag(&scene, id, size, X_CT);
  return sc.Render(scene);
}

TEST(TagDetector, CornerOrderIsTheLayoutsClaim) {
  // tag_layout.h claims the detector's p[0..3] are (-s/2, s/2), (s/2, s/2), (s/2, -s/2),
  // (-s/2, -s/2) in the tag frame (x along printed columns, y down the rows, z into the face).
  const SyntheticCamera sc(DefaultCamera(), 4);
  TagDetector detector(DetectorConfig{});
  std::vector<TagDetection> found;

  // Upright and facing the camera (X_CT rotation = identity): p[0] is the printed tag's
  // bottom-left corner in the image, then bottom-right, top-right, top-left.
  const Eigen::Isometry3d frontal = Pose({0.0, 0.0, 0.5}, {0, 0, 0});
  ASSERT_TRUE(detector.Detect(RenderTag(sc, 7, 0.1, frontal), &found).ok);
  ASSERT_EQ(found.size(), 1u);
  const auto& p = found[0].corners;
  EXPECT_LT(p[0].x, p[1].x);
  EXPECT_GT(p[0].y, p[3].y);  // image y grows downwards: p[0] is below p[3]
  EXPECT_GT(p[1].y, p[2].y);
  EXPECT_LT(p[3].x, p[2].x);

  // Any pose: the k-th detected corner is the projection of the k-th layout corner.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int checked = 0;
  for (int trial = 0; trial < 24; ++trial) {
    const Eigen::Isometry3d X_CT = Pose({0.08 * u(rng), 0.06 * u(rng), 0.5 + 0.2 * u(rng)},
                                        {0.6 * u(rng), 0.6 * u(rng), M_PI * u(rng)});
    ASSERT_TRUE(detector.Detect(RenderTag(sc, 7, 0.1, X_CT), &found).ok);
    if (found.size() != 1) continue;
    const auto truth = ProjectedCorners(sc, X_CT, 0.1);
    for (int k = 0; k < 4; ++k) EXPECT_LT(cv::norm(found[0].corners[k] - truth[k]), 0.5) << k;
    ++checked;
  }
  EXPECT_GE(checked, 20);
}

TEST(TagDetector, CornersFollowOpenCvsPixelConvention) {
  // The library puts pixel centres at +0.5; after the wrapper's correction the corners must be
  // unbiased against the exact projection (measured: mean |bias| < 0.005 px, RMS 0.08 px at
  // decimate 1 and 2; without the correction the bias is +0.5 px in x and y).
  const SyntheticCamera sc(DefaultCamera(), 4);
  for (const double decimate : {1.0, 2.0}) {
    DetectorConfig config;
    config.decimate = decimate;
    TagDetector detector(config);
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    double sx = 0, sy = 0, s2 = 0;
    int n = 0;
    std::vector<TagDetection> found;
    for (int trial = 0; trial < 30; ++trial) {
      const Eigen::Isometry3d X_CT = Pose({0.1 * u(rng), 0.07 * u(rng), 0.6 + 0.25 * u(rng)},
                                          {0.5 * u(rng), 0.5 * u(rng), M_PI * u(rng)});
      ASSERT_TRUE(detector.Detect(RenderTag(sc, 11, 0.1, X_CT), &found).ok);
      if (found.size() != 1) continue;
      const auto truth = ProjectedCorners(sc, X_CT, 0.1);
      for (int k = 0; k < 4; ++k) {
        const cv::Point2d e = found[0].corners[k] - truth[k];
        sx += e.x, sy += e.y, s2 += e.dot(e), ++n;
      }
    }
    ASSERT_GT(n, 80);
    EXPECT_NEAR(sx / n, 0.0, 0.03) << "decimate " << decimate;
    EXPECT_NEAR(sy / n, 0.0, 0.03) << "decimate " << decimate;
    EXPECT_LT(std::sqrt(s2 / n), 0.15) << "decimate " << decimate;
  }
}

TEST(TagDetector, ReportsIdsMarginsAndCentres) {
  const SyntheticCamera sc(DefaultCamera(), 4);
  SyntheticScene scene;
  AddTag(&scene, 3, 0.08, Pose({-0.1, 0.0, 0.6}, {0.1, 0.2, 0.0}));
  AddTag(&scene, 1, 0.08, Pose({0.1, 0.0, 0.6}, {-0.2, 0.1, 0.3}));
  const cv::Mat img = sc.Render(scene);
  TagDetector detector(DetectorConfig{});
  std::vector<TagDetection> found;
  ASSERT_TRUE(detector.Detect(img, &found).ok);
  ASSERT_EQ(found.size(), 2u);
  EXPECT_EQ(found[0].id, 1);  // sorted by id
  EXPECT_EQ(found[1].id, 3);
  for (const TagDetection& d : found) {
    EXPECT_EQ(d.hamming, 0);
    EXPECT_GT(d.decision_margin, 100.0);  // clean render: black 25, white 230
    EXPECT_FALSE(d.edge.verified);
    // The centre is where the diagonals cross.
    const cv::Point2d mid = 0.25 * (d.corners[0] + d.corners[1] + d.corners[2] + d.corners[3]);
    EXPECT_LT(cv::norm(d.centre - mid), 1.0);
  }
  // A blank image has no tags, and that is not a failure.
  const cv::Mat blank(480, 640, CV_8UC1, cv::Scalar(90));
  const DetectStatus status = detector.Detect(blank, &found);
  EXPECT_TRUE(status.ok);
  EXPECT_TRUE(found.empty());
}

TEST(TagDetector, ColourInputAndCallerPixelsUntouched) {
  const SyntheticCamera sc(DefaultCamera(), 4);
  const cv::Mat grey = RenderTag(sc, 5, 0.1, Pose({0.0, 0.0, 0.7}, {0.3, -0.2, 0.5}));
  cv::Mat bgr;
  cv::cvtColor(grey, bgr, cv::COLOR_GRAY2BGR);
  // Blur without decimation is where the library would blur its input in place.
  DetectorConfig config;
  config.decimate = 1.0;
  config.sigma = 0.8;
  TagDetector detector(config);
  std::vector<TagDetection> from_grey, from_bgr;
  const cv::Mat before = grey.clone();
  ASSERT_TRUE(detector.Detect(grey, &from_grey).ok);
  EXPECT_EQ(cv::norm(grey, before, cv::NORM_INF), 0.0);
  ASSERT_TRUE(detector.Detect(bgr, &from_bgr).ok);
  ASSERT_EQ(from_grey.size(), 1u);
  ASSERT_EQ(from_bgr.size(), 1u);
  for (int k = 0; k < 4; ++k)
    EXPECT_LT(cv::norm(from_grey[0].corners[k] - from_bgr[0].corners[k]), 1e-6);
  EXPECT_THROW((void)detector.Detect(cv::Mat(480, 640, CV_32FC1), &from_grey), vfg::Error);
  EXPECT_THROW((void)detector.Detect(cv::Mat(), &from_grey), vfg::Error);
}

// Virtual memory in use by this process [bytes].
long VirtualMemoryBytes() {
  std::ifstream statm("/proc/self/statm");
  long pages = 0;
  statm >> pages;
  return pages * sysconf(_SC_PAGESIZE);
}

TEST(TagDetectorDeathTest, WorkerThreadFailureIsAnErrorNotNoTags) {
  // Provoked for real: with the address space capped just above what the process uses, the
  // library's worker pool cannot map its threads' stacks; it then returns an empty list with
  // errno set. Run in a child process so that the cap cannot hurt other tests.
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(
      {
        DetectorConfig config;
        config.threads = 32;
        TagDetector detector(config);
        const cv::Mat blank(480, 640, CV_8UC1, cv::Scalar(90));
        std::vector<TagDetection> found;
        rlimit cap{};
        getrlimit(RLIMIT_AS, &cap);
        const rlimit saved = cap;
        cap.rlim_cur = static_cast<rlim_t>(VirtualMemoryBytes() + (64L << 20));
        setrlimit(RLIMIT_AS, &cap);
        const DetectStatus failed = detector.Detect(blank, &found);
        setrlimit(RLIMIT_AS, &saved);
        // Once memory is back, the next call starts the pool and succeeds.
        const DetectStatus recovered = detector.Detect(blank, &found);
        const bool ok = !failed.ok && failed.error_number != 0 && !failed.message.empty() &&
                        recovered.ok && found.empty();
        std::_Exit(ok ? 0 : 1);
      },
      ::testing::ExitedWithCode(0), "");
}

TEST(DetectorConfig, ParsesAndRejectsBadValues) {
  const auto parse = [](const std::string& yaml) {
    return vfg::ReadFieldsOver(vfg::ConfigNode::LoadString(yaml, "detector.yaml"),
                               DetectorConfig{});
  };
  const DetectorConfig c = parse(
      "family: tag36h11\nthreads: 2\ndecimate: 1.5\nsigma: 0.8\nrefine_edges: false\n"
      "decode_sharpening: 0.5\nmax_bits_corrected: 1\n");
  EXPECT_EQ(c.threads, 2);
  EXPECT_EQ(c.decimate, 1.5);
  EXPECT_EQ(c.sigma, 0.8);
  EXPECT_FALSE(c.refine_edges);
  EXPECT_EQ(c.decode_sharpening, 0.5);
  EXPECT_EQ(c.max_bits_corrected, 1);
  EXPECT_NO_THROW(parse("{}"));
  for (const std::string bad :
       {"family: tag16h5", "threads: 0", "threads: 65", "decimate: 2.5", "decimate: 0.5",
        "sigma: 11", "decode_sharpening: -1", "max_bits_corrected: 4", "decimat: 2", "threads: two",
        "refine_edges: maybe"}) {
    EXPECT_THROW(parse(bad), vfg::ConfigError) << bad;
  }
  // The error names the file, the line and the key.
  try {
    parse("threads: 1\ndecimate: 2.5\n");
    FAIL();
  } catch (const vfg::ConfigError& e) {
    EXPECT_EQ(e.key(), "decimate");
    EXPECT_EQ(e.line(), 2);
    EXPECT_NE(std::string(e.what()).find("detector.yaml:2"), std::string::npos) << e.what();
  }
  DetectorConfig bad;
  bad.threads = 0;
  EXPECT_THROW(bad.Validate(), vfg::Error);
  EXPECT_THROW(TagDetector{bad}, vfg::Error);
}

}  // namespace
}  // namespace vfg::cam::testing
