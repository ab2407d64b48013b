// Cross-check of the apriltag wrapper against an independent detector: OpenCV's aruco module
// with its AprilTag 36h11 dictionary (old 4.6 API), on the same renders.
#include <gtest/gtest.h>

#include <opencv2/aruco.hpp>
#include <random>

#include "camera/vision/tag_detector.h"
#include "synthetic_scene.h"
#include "vision_test_support.h"

namespace vfg::cam::testing {
namespace {

// aruco's corner k of an AprilTag-dictionary marker is apriltag's corner {1, 0, 3, 2}[k] (the
// tests below fail by whole tag sides otherwise). `offset` is subtracted from aruco's corners:
// its AprilTag refinement keeps the library's +0.5 px pixel convention (measured: mean bias
// +0.43 px in x and y before the fix), the contour method with cornerSubPix does not.
std::array<cv::Point2d, 4> ToDetectorOrder(const std::vector<cv::Point2f>& aruco, double offset) {
  const cv::Point2d o(offset, offset);
  return {cv::Point2d(aruco[1]) - o, cv::Point2d(aruco[0]) - o, cv::Point2d(aruco[3]) - o,
          cv::Point2d(aruco[2]) - o};
}

// Runs both detectors on 12 renders of three tags each; returns the worst corner difference
// between them and of each from the exact projection [px], and counts the tags each found.
struct CrossCheck {
  double worst_px = 0.0, ours_worst_truth_px = 0.0, theirs_worst_truth_px = 0.0;
  int ours = 0, theirs = 0, compared = 0, their_extra = 0;
};

CrossCheck Compare(int refinement, double offset, bool require_same_ids) {
  const SyntheticCamera sc(DefaultCamera(), 4);
  TagDetector detector(DetectorConfig{});
  const cv::Ptr<cv::aruco::Dictionary> dictionary =
      cv::aruco::getPredefinedDictionary(cv::aruco::DICT_APRILTAG_36h11);
  const cv::Ptr<cv::aruco::DetectorParameters> params = cv::aruco::DetectorParameters::create();
  params->cornerRefinementMethod = refinement;

  std::mt19937 rng(21);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  CrossCheck out;
  for (int trial = 0; trial < 12; ++trial) {
    // Three tags per image at random poses (up to ~40 degrees oblique), ids across the family,
    // on a light backdrop.
    SyntheticScene scene;
    scene.background = 170.0;
    const std::array<int, 3> ids = {trial, 100 + 7 * trial, 586 - trial};
    std::array<Eigen::Isometry3d, 3> X_CT;
    for (int i = 0; i < 3; ++i) {
      X_CT[i] = Pose({-0.16 + 0.16 * i, 0.05 * u(rng), 0.6 + 0.1 * u(rng)},
                     {0.5 * u(rng), 0.5 * u(rng), M_PI * u(rng)});
      AddTag(&scene, ids[i], 0.07, X_CT[i]);
    }
    const cv::Mat img = sc.Render(scene);

    std::vector<TagDetection> ours;
    EXPECT_TRUE(detector.Detect(img, &ours).ok);
    std::vector<std::vector<cv::Point2f>> corners;
    std::vector<int> theirs;
    cv::aruco::detectMarkers(img, dictionary, corners, theirs, params);
    out.ours += static_cast<int>(ours.size());
    out.theirs += static_cast<int>(theirs.size());

    std::vector<int> our_ids, their_ids = theirs;
    for (const TagDetection& d : ours) our_ids.push_back(d.id);
    std::sort(their_ids.begin(), their_ids.end());
    if (require_same_ids) {
      EXPECT_EQ(our_ids, their_ids) << "trial " << trial;
    }

    for (std::size_t j = 0; j < theirs.size(); ++j) {
      const auto it = std::find_if(ours.begin(), ours.end(),
                                   [&](const TagDetection& d) { return d.id == theirs[j]; });
      if (it == ours.end()) {
        ++out.their_extra;
        continue;
      }
      const std::array<cv::Point2d, 4> mapped = ToDetectorOrder(corners[j], offset);
      const std::size_t i = std::find(ids.begin(), ids.end(), theirs[j]) - ids.begin();
      const std::array<Eigen::Vector3d, 4> c_T = TagCornersInTag(0.07);
      for (int k = 0; k < 4; ++k) {
        const cv::Point2d truth = sc.Project(X_CT[i] * c_T[k]);
        out.ours_worst_truth_px =
            std::max(out.ours_worst_truth_px, cv::norm(it->corners[k] - truth));
        out.theirs_worst_truth_px =
            std::max(out.theirs_worst_truth_px, cv::norm(mapped[k] - truth));
        const double e = cv::norm(mapped[k] - it->corners[k]);
        out.worst_px = std::max(out.worst_px, e);
        EXPECT_LT(e, 1.0) << "id " << theirs[j] << " corner " << k << " trial " << trial;
      }
      ++out.compared;
    }
  }
  return out;
}

TEST(ArucoCrossCheck, AprilTagRefinementFindsTheSameIdsAndCorners) {
  // aruco's AprilTag-2 quad detection (OpenCV's own implementation) finds every tag ours does.
  const CrossCheck c = Compare(cv::aruco::CORNER_REFINE_APRILTAG, 0.5, true);
  EXPECT_EQ(c.ours, 36);
  EXPECT_EQ(c.compared, 36);
  // Measured: ours within 0.23 px of the exact projection, aruco's within 0.8 px.
  EXPECT_LT(c.ours_worst_truth_px, 0.35);
  EXPECT_LT(c.theirs_worst_truth_px, 1.0);
  RecordProperty("worst_corner_difference_px", std::to_string(c.worst_px));
}

TEST(ArucoCrossCheck, ContourDetectorWithSubpixelCornersAgrees) {
  // aruco's contour-based candidates with cornerSubPix: independent of any apriltag code. It
  // misses some tags (measured: 27 of 36 here, 24 of 36 on a darker backdrop, 35 of 36 on a
  // white one), but what it finds has our ids and our corners.
  const CrossCheck c = Compare(cv::aruco::CORNER_REFINE_SUBPIX, 0.0, false);
  EXPECT_EQ(c.ours, 36);
  EXPECT_EQ(c.their_extra, 0);
  EXPECT_GE(c.compared, 24);
  // Measured: ours within 0.21 px of the exact projection, aruco's within 0.43 px.
  EXPECT_LT(c.ours_worst_truth_px, 0.35);
  EXPECT_LT(c.theirs_worst_truth_px, 0.7);
  RecordProperty("worst_corner_difference_px", std::to_string(c.worst_px));
}

}  // namespace
}  // namespace vfg::cam::testing
