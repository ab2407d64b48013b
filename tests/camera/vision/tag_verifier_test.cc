#include "camera/vision/tag_verifier.h"

#include <gtest/gtest.h>

#include <cmath>

#include "camera/vision/vision_benchmark.h"
#include "synthetic_scene.h"
#include "vision_test_support.h"

namespace vfg::cam::testing {
namespace {

struct Rendered {
  cv::Mat image;
  TagDetection detection;
};

// One tag rendered and detected; `cover` adds a card 1 cm in front over x_T < cover_x.
Rendered DetectOne(const SyntheticCamera& sc, const Eigen::Isometry3d& X_CT, double cover_x = -1,
                   double cover_grey = 128.0) {
  SyntheticScene scene;
  AddTag(&scene, 12, 0.1, X_CT);
  if (cover_x > -0.5) {
    SyntheticQuad card;
    card.X_CQ = X_CT;
    card.X_CQ.translation() -= X_CT.linear().col(2) * 0.01;
    card.x_range = {-0.2, cover_x};
    card.y_range = {-0.2, 0.2};
    card.grey = cover_grey;
    scene.quads.push_back(card);
  }
  Rendered r;
  r.image = sc.Render(scene);
  TagDetector detector(DetectorConfig{});
  std::vector<TagDetection> found;
  EXPECT_TRUE(detector.Detect(r.image, &found).ok);
  EXPECT_EQ(found.size(), 1u);
  if (!found.empty()) r.detection = found[0];
  return r;
}

TEST(TagEdgeVerifier, CleanTagsPass) {
  for (const CameraConfig& cam : {DefaultCamera(), DistortedCamera()}) {
    const SyntheticCamera sc(cam, 4);
    const TagEdgeVerifier verifier(cam);
    for (const Eigen::Isometry3d& X_CT :
         {Pose({0.0, 0.0, 0.6}, {0.2, 0.3, 0.4}), Pose({0.25, 0.15, 0.8}, {-0.6, 0.2, 2.0}),
          Pose({-0.2, 0.1, 1.1}, {0.9, 0.0, -1.0})}) {
      Rendered r = DetectOne(sc, X_CT);
      verifier.Verify(r.image, &r.detection);
      const EdgeCheck& e = r.detection.edge;
      EXPECT_TRUE(e.verified);
      // Measured on clean renders: support 1, offsets <= 0.3 px, residuals <= 0.3 px.
      EXPECT_EQ(e.support, 1.0);
      EXPECT_LT(e.max_offset_px, 0.4);
      EXPECT_LT(e.max_residual_px, 0.4);
      EXPECT_EQ(e.cell_mismatches, 0);
      EXPECT_NEAR(e.contrast, 205.0, 10.0);  // white 230 - black 25
    }
  }
}

TEST(TagEdgeVerifier, MisplacedCornersAreSeen) {
  const CameraConfig cam = DefaultCamera();
  const SyntheticCamera sc(cam, 4);
  const TagEdgeVerifier verifier(cam);
  const Rendered r = DetectOne(sc, Pose({0.05, 0.02, 0.9}, {0.3, -0.4, 0.5}));
  // A corner moved by d pixels shows as an edge offset of about d at that corner.
  for (const double d : {0.5, 1.0, 1.5, 3.0}) {
    TagDetection moved = r.detection;
    moved.corners[1].y += d;
    verifier.Verify(r.image, &moved);
    EXPECT_NEAR(moved.edge.max_offset_px, 0.9 * d, 0.35) << d;
  }
  // Corners off by a whole cell read the pattern shifted: cells mismatch.
  TagDetection shifted = r.detection;
  const cv::Point2d cell = (r.detection.corners[1] - r.detection.corners[0]) * (1.0 / 8.0);
  for (cv::Point2d& c : shifted.corners) c += cell;
  verifier.Verify(r.image, &shifted);
  EXPECT_GT(shifted.edge.cell_mismatches, 10);
  // Another id's pattern does not match the image.
  TagDetection other = r.detection;
  other.id = 13;
  verifier.Verify(r.image, &other);
  EXPECT_GT(other.edge.cell_mismatches, 5);
}

TEST(TagEdgeVerifier, OccludersAndTheBorderAreSeen) {
  const CameraConfig cam = DefaultCamera();
  const SyntheticCamera sc(cam, 4);
  const TagEdgeVerifier verifier(cam);
  // A mid-grey card over the quiet zone and the edge on one side: the quiet zone there is not
  // white, and the remaining step is half as high.
  Rendered r = DetectOne(sc, Pose({0.0, 0.0, 0.6}, {0.1, 0.2, 0.0}), -0.045, 128.0);
  verifier.Verify(r.image, &r.detection);
  EXPECT_GT(r.detection.edge.cell_mismatches, 3);
  // A light card across the edge near one corner: the step vanishes along part of the edge.
  Rendered l = DetectOne(sc, Pose({0.0, 0.0, 0.6}, {0.1, 0.2, 0.0}), -0.04, 230.0);
  verifier.Verify(l.image, &l.detection);
  EXPECT_TRUE(l.detection.edge.support < 0.9 || l.detection.edge.cell_mismatches > 0);
  // A tag whose quiet zone leaves the image cannot be read all round.
  const double x = (630.0 - 319.5) / 600.0 * 0.6 - 0.05;  // black square ends ~10 px inside
  Rendered b = DetectOne(sc, Pose({x, 0.0, 0.6}, {0.0, 0.0, 0.0}));
  verifier.Verify(b.image, &b.detection);
  EXPECT_GT(b.detection.edge.cell_mismatches, 0);
  // A colour image is not what it reads: it says so rather than guessing.
  TagDetection d = r.detection;
  verifier.Verify(cv::Mat(480, 640, CV_8UC3, cv::Scalar::all(0)), &d);
  EXPECT_TRUE(d.edge.verified);
  EXPECT_FALSE(std::isfinite(d.edge.max_offset_px));
}

TEST(TagEdgeVerifier, NoiseRaisesTheMeasuredSpreadNotTheVerdict) {
  // With sigma 20 grey-level noise the per-sample steps scatter more (residual_sigma grows), and
  // the estimator's tolerances grow with it: a clean tag must still pass.
  const CameraConfig cam = DefaultCamera();
  const SyntheticCamera sc(cam, 4);
  const TagEdgeVerifier verifier(cam);
  Rendered r = DetectOne(sc, Pose({0.0, 0.02, 0.7}, {0.3, 0.3, 0.3}));
  const cv::Mat noisy = AddPixelNoise(r.image, 20.0, 7);
  verifier.Verify(r.image, &r.detection);
  const double clean_sigma = r.detection.edge.residual_sigma_px;
  TagDetection n = r.detection;
  verifier.Verify(noisy, &n);
  EXPECT_GT(n.edge.residual_sigma_px, clean_sigma);
  EXPECT_EQ(n.edge.support, 1.0);
  EXPECT_EQ(n.edge.cell_mismatches, 0);
  const PoseEstimatorConfig g;
  EXPECT_LT(n.edge.max_residual_px,
            std::max(g.max_edge_residual_px, g.edge_noise_sigmas * n.edge.residual_sigma_px));
}

}  // namespace
}  // namespace vfg::cam::testing
