// Pose from detections: recovered poses on renders with exact ground truth, the ambiguity, the
// gates and the consistency check. Images come from the test-only generator (synthetic_scene.h).
#include "camera/vision/pose_estimator.h"

#include <gtest/gtest.h>

#include <random>

#include "camera/vision/vision_pipeline.h"
#include "core/error.h"
#include "synthetic_scene.h"
#include "vision_test_support.h"

namespace vfg::cam::testing {
namespace {

PoseResult EstimateOnce(const PoseEstimatorConfig& config, const CameraConfig& camera,
                        const TagLayout& layout, const cv::Mat& image) {
  const PoseEstimator estimator(config, camera, layout);
  PoseEstimatorState state;
  return estimator.Estimate(DetectVerified(image, camera), 0, std::nullopt, &state);
}

cv::Mat RenderSingleTag(const SyntheticCamera& sc, int id, double size,
                        const Eigen::Isometry3d& X_CT) {
  SyntheticScene scene;
  // The tag printed on a larger card, as on the prism's faces.
  SyntheticQuad card;
  card.X_CQ = X_CT;
  card.X_CQ.translation() += X_CT.linear().col(2) * 0.0005;
  card.x_range = {-size, size};
  card.y_range = {-size, size};
  card.grey = 160.0;
  scene.quads.push_back(card);
  AddTag(&scene, id, size, X_CT);
  return sc.Render(scene);
}

std::string Why(const PoseResult& r) {
  const Unavailable* u = std::get_if<Unavailable>(&r);
  return u == nullptr ? "measurement" : std::string(EnumName(u->reason)) + ": " + u->detail;
}

TEST(PoseEstimator, SingleTagPosesRecovered) {
  // One 0.1 m tag, 0.4 to 1.0 m away, tilted 15 to 45 degrees about varied axes (the near-frontal
  // ambiguity has its own test). Worst errors measured here: 0.2 mm / 0.14 deg at 0.4 m, 1.0 mm /
  // 0.31 deg at 0.7 m, 2.6 mm / 0.52 deg at 1.0 m.
  const CameraConfig cam = DefaultCamera();
  const SyntheticCamera sc(cam, 4);
  const TagLayout layout = SingleTagLayout(4, 0.1);
  double worst_t = 0.0, worst_r = 0.0;
  int n = 0;
  for (const double z : {0.4, 0.7, 1.0}) {
    for (const double tilt_deg : {15.0, 30.0, 45.0}) {
      for (const double axis : {0.0, 1.2, 2.5}) {
        const double tilt = Radians(tilt_deg);
        const Eigen::Isometry3d X_CT =
            Pose({0.03, -0.02, z}, {tilt * std::cos(axis), tilt * std::sin(axis), 0.4 * axis});
        const PoseResult r =
            EstimateOnce(PoseEstimatorConfig{}, cam, layout, RenderSingleTag(sc, 4, 0.1, X_CT));
        const ObjectPoseMeasurement* m = Measurement(r);
        ASSERT_NE(m, nullptr) << z << " m, " << tilt_deg << " deg: " << Why(r);
        EXPECT_EQ(m->tag_ids, std::vector<int>{4});
        EXPECT_FALSE(m->ambiguous);
        worst_t = std::max(worst_t, TranslationErrorMm(m->X_CO, X_CT));
        worst_r = std::max(worst_r, RotationErrorDeg(m->X_CO, X_CT));
        // Errors follow the predicted precision (measured: at most 1.6 sigma in translation,
        // 1.9 sigma in rotation; sigma grows as z^2, 1.6 mm / 0.5 deg at 1 m).
        EXPECT_LT(TranslationErrorMm(m->X_CO, X_CT), 3.0 * 1000.0 * m->translation_sigma_m + 0.2);
        EXPECT_LT(RotationErrorDeg(m->X_CO, X_CT), 3.0 * m->rotation_sigma_deg + 0.1);
        EXPECT_LT(m->reprojection_rms_px, 0.3);
        ++n;
      }
    }
  }
  EXPECT_EQ(n, 27);
  EXPECT_LT(worst_t, 3.0);
  EXPECT_LT(worst_r, 0.6);
  RecordProperty("worst_translation_mm", std::to_string(worst_t));
  RecordProperty("worst_rotation_deg", std::to_string(worst_r));
}

TEST(PoseEstimator, PrismPosesRecoveredFromSeveralTags) {
  // Joint PnP over every usable tag (IPPE seeds + LM). Measured worst over these poses: 1.4 mm
  // and 0.19 deg for the object origin (which is ~0.2 m from the tags).
  const CameraConfig cam = DefaultCamera();
  const SyntheticCamera sc(cam, 4);
  const TagLayout layout = PrismLayout();
  double worst_t = 0.0, worst_r = 0.0;
  int multi = 0;
  for (const Eigen::Isometry3d& X_CO : PrismPoses()) {
    const PoseResult r =
        EstimateOnce(PoseEstimatorConfig{}, cam, layout, sc.Render(ObjectScene(layout, X_CO)));
    const ObjectPoseMeasurement* m = Measurement(r);
    ASSERT_NE(m, nullptr) << Why(r);
    if (m->tag_ids.size() < 2) continue;
    ++multi;
    EXPECT_FALSE(m->ambiguous);
    EXPECT_EQ(m->tag_ids.size(), m->decision_margins.size());
    EXPECT_LT(m->reprojection_rms_px, 0.3);
    EXPECT_GT(m->translation_sigma_m, 0.0);
    worst_t = std::max(worst_t, TranslationErrorMm(m->X_CO, X_CO));
    worst_r = std::max(worst_r, RotationErrorDeg(m->X_CO, X_CO));
  }
  EXPECT_GE(multi, 12);
  EXPECT_LT(worst_t, 2.5);
  EXPECT_LT(worst_r, 0.3);
  RecordProperty("worst_translation_mm", std::to_string(worst_t));
  RecordProperty("worst_rotation_deg", std::to_string(worst_r));
}

TEST(PoseEstimator, DistortionOnAndOff) {
  // The same tags near the image corners, where barrel distortion moves pixels by ~6 px.
  // With the corners undistorted the pose is as good as without distortion; treating the
  // distorted corners as ideal would be far off.
  const CameraConfig plain = DefaultCamera(), bent = DistortedCamera();
  const SyntheticCamera sc_plain(plain, 4), sc_bent(bent, 4);
  const TagLayout layout = SingleTagLayout(2, 0.1);
  double worst_plain = 0.0, worst_bent = 0.0, worst_ignored = 0.0;
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(-0.3, -0.2, 0.8), Eigen::Vector3d(0.3, 0.2, 0.8),
                                   Eigen::Vector3d(0.28, -0.19, 0.75)}) {
    const Eigen::Isometry3d X_CT = Pose(p, {0.35, -0.3, 0.2});
    const auto error = [&](const PoseResult& r) {
      const ObjectPoseMeasurement* m = Measurement(r);
      EXPECT_NE(m, nullptr) << Why(r);
      return m == nullptr ? 1e9 : TranslationErrorMm(m->X_CO, X_CT);
    };
    worst_plain =
        std::max(worst_plain, error(EstimateOnce(PoseEstimatorConfig{}, plain, layout,
                                                 RenderSingleTag(sc_plain, 2, 0.1, X_CT))));
    const cv::Mat distorted = RenderSingleTag(sc_bent, 2, 0.1, X_CT);
    worst_bent =
        std::max(worst_bent, error(EstimateOnce(PoseEstimatorConfig{}, bent, layout, distorted)));
    // The estimator told there is no distortion (gates off: its edge checks would object).
    PoseEstimatorConfig loose;
    loose.verify_edges = false;
    loose.max_translation_sigma_m = 1.0;
    loose.max_rotation_sigma_deg = 90.0;
    loose.max_unresolved_ambiguity_deg = 180.0;
    loose.max_reprojection_rms_px = 50.0;
    loose.max_tag_reprojection_rms_px = 50.0;
    const PoseEstimator wrong(loose, plain, layout);
    PoseEstimatorState state;
    TagDetector detector(DetectorConfig{});
    std::vector<TagDetection> found;
    ASSERT_TRUE(detector.Detect(distorted, &found).ok);
    worst_ignored = std::max(worst_ignored, error(wrong.Estimate(found, 0, std::nullopt, &state)));
  }
  // Measured: 0.5 mm without distortion, 0.6 mm with it undistorted, 30+ mm ignoring it.
  EXPECT_LT(worst_plain, 1.5);
  EXPECT_LT(worst_bent, 1.5);
  EXPECT_GT(worst_ignored, 10.0);
  RecordProperty("worst_plain_mm", std::to_string(worst_plain));
  RecordProperty("worst_undistorted_mm", std::to_string(worst_bent));
  RecordProperty("worst_distortion_ignored_mm", std::to_string(worst_ignored));
}

TEST(PoseEstimator, NearFrontalAmbiguityResolvedByThePreviousEstimate) {
  // A 0.1 m tag 0.9 m away tilted 5 degrees: IPPE's two solutions (about 11 degrees apart) fit
  // the corners about equally well.
  const CameraConfig cam = DefaultCamera();
  const SyntheticCamera sc(cam, 4);
  const TagLayout layout = SingleTagLayout(9, 0.1);
  const double tilt = Radians(5.0);
  const Eigen::Isometry3d X_CT = Pose({0.02, -0.01, 0.9}, {tilt, 0.5 * tilt, 0.3});
  const Eigen::Isometry3d X_flip = Pose({0.02, -0.01, 0.9}, {-tilt, -0.5 * tilt, 0.3});
  const std::vector<TagDetection> found = DetectVerified(RenderSingleTag(sc, 9, 0.1, X_CT), cam);
  const PoseEstimator estimator(PoseEstimatorConfig{}, cam, layout);

  // No previous estimate: the two candidates differ too much to pick one.
  PoseEstimatorState fresh;
  const PoseResult none = estimator.Estimate(found, 0, std::nullopt, &fresh);
  ASSERT_TRUE(std::holds_alternative<Unavailable>(none));
  EXPECT_EQ(std::get<Unavailable>(none).reason, UnavailableReason::kAmbiguous);
  EXPECT_FALSE(fresh.last.has_value());

  // A previous estimate 33 ms earlier, a little off the truth: the right solution is taken.
  PoseEstimatorState tracking;
  tracking.last =
      PoseEstimatorState::Accepted{0, X_CT * Pose({0.002, 0, 0}, {0.01, 0.0, 0.0}), std::nullopt};
  const PoseResult r = estimator.Estimate(found, 33'000, std::nullopt, &tracking);
  const ObjectPoseMeasurement* m = Measurement(r);
  ASSERT_NE(m, nullptr) << Why(r);
  EXPECT_TRUE(m->ambiguous);
  EXPECT_EQ(m->resolution, AmbiguityResolution::kPreviousEstimate);
  // Measured 1.6 deg, with a predicted sigma of 1.05 deg; the other solution is 11 deg off.
  EXPECT_LT(RotationErrorDeg(m->X_CO, X_CT), 2.5);
  EXPECT_EQ(tracking.last->t_capture_us, 33'000);

  // The previous estimate decides: one at the mirrored tilt gets the mirrored solution (which
  // the default precision gate would reject: its predicted sigma is 2.7 deg).
  PoseEstimatorConfig lenient;
  lenient.max_rotation_sigma_deg = 10.0;
  lenient.max_translation_sigma_m = 0.05;
  PoseEstimatorState mirrored;
  mirrored.last = PoseEstimatorState::Accepted{0, X_flip, std::nullopt};
  const PoseResult f =
      PoseEstimator(lenient, cam, layout).Estimate(found, 33'000, std::nullopt, &mirrored);
  ASSERT_NE(Measurement(f), nullptr) << Why(f);
  // (X_flip only approximates IPPE's other solution: measured 3.8 deg from it, 11 from the truth.)
  EXPECT_GT(RotationErrorDeg(Measurement(f)->X_CO, X_CT), 6.0);
  EXPECT_LT(RotationErrorDeg(Measurement(f)->X_CO, X_flip),
            RotationErrorDeg(Measurement(f)->X_CO, X_CT));

  // Without history, an ambiguity between candidates that differ less than the configured
  // angle is accepted and flagged.
  PoseEstimatorConfig tolerant;
  tolerant.max_unresolved_ambiguity_deg = 30.0;
  PoseEstimatorState alone;
  const PoseResult u =
      PoseEstimator(tolerant, cam, layout).Estimate(found, 0, std::nullopt, &alone);
  ASSERT_NE(Measurement(u), nullptr) << Why(u);
  EXPECT_TRUE(Measurement(u)->ambiguous);
  EXPECT_EQ(Measurement(u)->resolution, AmbiguityResolution::kUnresolved);
}

TEST(PoseEstimator, HalfCoveredTagIsRejectedOrAccurate) {
  // An occluding card 1 cm in front of the tag covering 10 to 60 % of it, from different sides,
  // dark, mid-grey and light: every measurement is either unavailable or within 5 mm / 3 deg.
  const CameraConfig cam = DefaultCamera();
  const SyntheticCamera sc(cam, 4);
  const TagLayout layout = SingleTagLayout(6, 0.1);
  int accepted = 0, trials = 0;
  for (const double fraction : {0.1, 0.3, 0.5, 0.6}) {
    for (const double grey : {30.0, 128.0, 220.0}) {
      for (const double side : {0.0, 1.6, 3.5}) {
        const Eigen::Isometry3d X_CT = Pose({0.0, 0.0, 0.7}, {0.3, -0.25, side});
        SyntheticScene scene;
        AddTag(&scene, 6, 0.1, X_CT);
        SyntheticQuad card;
        card.X_CQ = X_CT;
        card.X_CQ.translation() -= X_CT.linear().col(2) * 0.01;  // toward the camera
        card.x_range = {-0.1, -0.05 + fraction * 0.1};           // covers that share of x
        card.y_range = {-0.1, 0.1};
        card.grey = grey;
        scene.quads.push_back(card);
        const PoseResult r = EstimateOnce(PoseEstimatorConfig{}, cam, layout, sc.Render(scene));
        ++trials;
        if (const ObjectPoseMeasurement* m = Measurement(r)) {
          ++accepted;
          EXPECT_LT(TranslationErrorMm(m->X_CO, X_CT), 5.0) << fraction << " " << grey;
          EXPECT_LT(RotationErrorDeg(m->X_CO, X_CT), 3.0) << fraction << " " << grey;
        }
      }
    }
  }
  EXPECT_EQ(trials, 36);
  RecordProperty("accepted", std::to_string(accepted));
}

TEST(PoseEstimator, OccludedTagOfThePrismIsNotTrusted) {
  // The prism with one visible tag half covered by a dark card: the measurement comes from the
  // other tags (or is unavailable), never a wrong pose.
  const CameraConfig cam = DefaultCamera();
  const SyntheticCamera sc(cam, 4);
  const TagLayout layout = PrismLayout();
  int checked = 0;
  for (const Eigen::Isometry3d& X_CO : PrismPoses()) {
    for (const TagPlacement& tag : layout.tags) {
      SyntheticScene scene = ObjectScene(layout, X_CO);
      const Eigen::Isometry3d X_CT = X_CO * tag.X_OT;
      if (X_CT.linear().col(2).dot(X_CT.translation().normalized()) < 0.5) continue;  // unseen
      SyntheticQuad card;
      card.X_CQ = X_CT;
      card.X_CQ.translation() -= X_CT.linear().col(2) * 0.01;
      card.x_range = {-0.1, 0.0};
      card.y_range = {-0.1, 0.1};
      card.grey = 30.0;
      scene.quads.push_back(card);
      const PoseResult r = EstimateOnce(PoseEstimatorConfig{}, cam, layout, sc.Render(scene));
      if (const ObjectPoseMeasurement* m = Measurement(r)) {
        EXPECT_LT(TranslationErrorMm(m->X_CO, X_CO), 5.0);
        EXPECT_LT(RotationErrorDeg(m->X_CO, X_CO), 3.0);
      }
      ++checked;
      break;
    }
  }
  EXPECT_GE(checked, 12);
}

TEST(PoseEstimator, InconsistentJumpRejectedInsideTheWindowOnly) {
  const CameraConfig cam = DefaultCamera();
  const SyntheticCamera sc(cam, 4);
  const TagLayout layout = SingleTagLayout(3, 0.1);
  const PoseEstimator estimator(PoseEstimatorConfig{}, cam, layout);
  const Eigen::Isometry3d A = Pose({0.0, 0.0, 0.6}, {0.4, 0.2, 0.1});
  const Eigen::Isometry3d B = Pose({0.1, 0.0, 0.6}, {0.4, 0.2, 0.1});  // 10 cm to the side
  const std::vector<TagDetection> at_a = DetectVerified(RenderSingleTag(sc, 3, 0.1, A), cam);
  const std::vector<TagDetection> at_b = DetectVerified(RenderSingleTag(sc, 3, 0.1, B), cam);

  PoseEstimatorState state;
  ASSERT_NE(Measurement(estimator.Estimate(at_a, 0, std::nullopt, &state)), nullptr);
  // 33 ms later: 10 cm is more than 2 cm + 1 m/s * 33 ms.
  const PoseResult jump = estimator.Estimate(at_b, 33'333, std::nullopt, &state);
  ASSERT_TRUE(std::holds_alternative<Unavailable>(jump));
  EXPECT_EQ(std::get<Unavailable>(jump).reason, UnavailableReason::kInconsistentJump);
  EXPECT_EQ(state.last->t_capture_us, 0);  // a rejection does not move the reference
  // The same image 0.6 s after the last accepted estimate (window 0.5 s): accepted.
  EXPECT_NE(Measurement(estimator.Estimate(at_b, 600'000, std::nullopt, &state)), nullptr);
  EXPECT_EQ(state.images, 3);
  EXPECT_EQ(state.accepted, 2);

  // With X_WC the check runs in the world: the camera moved 10 cm, the object did not.
  PoseEstimatorState world;
  const Eigen::Isometry3d X_WC0 = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_WC1 = X_WC0;
  X_WC1.translation() = A.translation() - B.translation();  // so that X_WC1 * B = X_WC0 * A
  ASSERT_NE(Measurement(estimator.Estimate(at_a, 0, X_WC0, &world)), nullptr);
  const PoseResult moved = estimator.Estimate(at_b, 33'333, X_WC1, &world);
  const ObjectPoseMeasurement* m = Measurement(moved);
  ASSERT_NE(m, nullptr) << Why(moved);
  ASSERT_TRUE(m->X_WO.has_value());
  EXPECT_LT(TranslationErrorMm(*m->X_WO, X_WC0 * A), 2.0);
  EXPECT_LT((m->X_WO->matrix() - (X_WC1 * m->X_CO).matrix()).norm(), 1e-12);
}

// Detections made up for the gate tests: the exact projected corners of a tag, verified.
TagDetection MadeUp(int id, const SyntheticCamera& sc, const Eigen::Isometry3d& X_CT, double size) {
  TagDetection d;
  d.id = id;
  d.decision_margin = 150.0;
  const std::array<Eigen::Vector3d, 4> c = TagCornersInTag(size);
  for (int k = 0; k < 4; ++k) d.corners[k] = sc.Project(X_CT * c[k]);
  d.centre = sc.Project(X_CT.translation());
  d.edge.verified = true;
  d.edge.support = 1.0;
  d.edge.contrast = 200.0;
  return d;
}

UnavailableReason ReasonOf(const PoseResult& r) {
  EXPECT_TRUE(std::holds_alternative<Unavailable>(r));
  return std::holds_alternative<Unavailable>(r) ? std::get<Unavailable>(r).reason
                                                : UnavailableReason::kNoTag;
}

TEST(PoseEstimator, GatesSayWhyThereIsNoMeasurement) {
  const CameraConfig cam = DefaultCamera();
  const SyntheticCamera sc(cam, 1);
  const TagLayout layout = SingleTagLayout(3, 0.1);
  const Eigen::Isometry3d X_CT = Pose({0.0, 0.0, 0.6}, {0.4, 0.2, 0.1});
  const TagDetection good = MadeUp(3, sc, X_CT, 0.1);
  const auto run = [&](std::vector<TagDetection> d, PoseEstimatorConfig c = {}) {
    PoseEstimatorState state;
    return PoseEstimator(c, cam, layout).Estimate(d, 7, std::nullopt, &state);
  };
  ASSERT_NE(Measurement(run({good})), nullptr) << Why(run({good}));
  EXPECT_LT(TranslationErrorMm(Measurement(run({good}))->X_CO, X_CT), 1e-3);

  EXPECT_EQ(ReasonOf(run({})), UnavailableReason::kNoTag);
  EXPECT_EQ(ReasonOf(run({MadeUp(8, sc, X_CT, 0.1)})), UnavailableReason::kNoTag);  // not ours
  EXPECT_EQ(ReasonOf(run({good, good})), UnavailableReason::kDuplicateTag);
  TagDetection d = good;
  d.hamming = 1;
  EXPECT_EQ(ReasonOf(run({d})), UnavailableReason::kHamming);
  d = good;
  d.decision_margin = 10.0;
  EXPECT_EQ(ReasonOf(run({d})), UnavailableReason::kDecisionMargin);
  EXPECT_EQ(ReasonOf(run({MadeUp(3, sc, Pose({0.27, 0.0, 0.6}, {0.4, 0.2, 0.1}), 0.1)})),
            UnavailableReason::kImageBorder);
  EXPECT_EQ(ReasonOf(run({MadeUp(3, sc, Pose({0.0, 0.0, 6.0}, {0.4, 0.2, 0.1}), 0.1)})),
            UnavailableReason::kTooFewPixels);
  d = good;
  d.edge = EdgeCheck{};  // never verified
  EXPECT_EQ(ReasonOf(run({d})), UnavailableReason::kEdgeCheck);
  PoseEstimatorConfig unchecked;
  unchecked.verify_edges = false;
  EXPECT_NE(Measurement(run({d}, unchecked)), nullptr);
  d = good;
  d.edge.support = 0.5;
  EXPECT_EQ(ReasonOf(run({d})), UnavailableReason::kEdgeCheck);
  d = good;
  d.edge.cell_mismatches = 3;
  EXPECT_EQ(ReasonOf(run({d})), UnavailableReason::kEdgeCheck);
  d = good;
  d.corners[2] += cv::Point2d(4.0, -3.0);  // not a square's projection any more
  EXPECT_EQ(ReasonOf(run({d}, unchecked)), UnavailableReason::kReprojectionError);
  d = good;
  d.corners[1] = d.corners[0];  // degenerate: no pose at all, and no exception either
  d.corners[2] = d.corners[3];
  EXPECT_EQ(ReasonOf(run({d}, unchecked)), UnavailableReason::kTooFewPixels);
  d = good;
  d.corners = {cv::Point2d(300, 200), cv::Point2d(320, 210), cv::Point2d(340, 220),
               cv::Point2d(360, 230)};  // collinear but long sides
  EXPECT_EQ(ReasonOf(run({d}, unchecked)), UnavailableReason::kReprojectionError);
  // A 0.1 m tag 2.5 m away: about 24 px, predicted error of the origin beyond 2.5 mm (and the
  // planar ambiguity, which would be reported first, allowed).
  PoseEstimatorConfig any_ambiguity;
  any_ambiguity.max_unresolved_ambiguity_deg = 180.0;
  EXPECT_EQ(
      ReasonOf(run({MadeUp(3, sc, Pose({0.0, 0.0, 2.5}, {0.6, 0.3, 0.1}), 0.1)}, any_ambiguity)),
      UnavailableReason::kImprecise);

  // The details name the tag and the value.
  d = good;
  d.decision_margin = 10.0;
  const Unavailable u = std::get<Unavailable>(run({d}));
  EXPECT_EQ(u.t_capture_us, 7);
  ASSERT_EQ(u.rejected.size(), 1u);
  EXPECT_EQ(u.rejected[0].id, 3);
  EXPECT_EQ(u.rejected[0].value, 10.0);
  EXPECT_NE(u.detail.find("tag 3"), std::string::npos) << u.detail;
  EXPECT_NE(u.detail.find("decision margin"), std::string::npos) << u.detail;
}

TEST(PoseEstimator, TagThatDisagreesWithTheOthersIsDropped) {
  // Prism detections with one tag's corners shifted (as a wrongly decoded quad would be): the
  // joint fit drops it and still measures the pose from the others.
  const CameraConfig cam = DefaultCamera();
  const SyntheticCamera sc(cam, 4);
  const TagLayout layout = PrismLayout();
  PoseEstimatorConfig config;
  config.verify_edges = false;  // the made-up corners are not in any image
  // What is left may be one tag, less precise than the default gate wants.
  config.max_translation_sigma_m = 0.01;
  const PoseEstimator estimator(config, cam, layout);
  int checked = 0;
  for (const Eigen::Isometry3d& X_CO : PrismPoses()) {
    std::vector<TagDetection> found = DetectVerified(sc.Render(ObjectScene(layout, X_CO)), cam);
    if (found.size() < 2) continue;
    for (cv::Point2d& c : found[1].corners) c += cv::Point2d(3.0, 2.0);
    found[1].corners[0] += cv::Point2d(2.0, 0.0);
    PoseEstimatorState state;
    const PoseResult r = estimator.Estimate(found, 0, std::nullopt, &state);
    const ObjectPoseMeasurement* m = Measurement(r);
    ASSERT_NE(m, nullptr) << Why(r);
    EXPECT_EQ(std::count(m->tag_ids.begin(), m->tag_ids.end(), found[1].id), 0);
    ASSERT_FALSE(m->rejected.empty());
    EXPECT_EQ(m->rejected[0].id, found[1].id);
    EXPECT_EQ(m->rejected[0].reason, UnavailableReason::kReprojectionError);
    EXPECT_LT(TranslationErrorMm(m->X_CO, X_CO), 3.0 * 1000.0 * m->translation_sigma_m + 0.2);
    EXPECT_LT(RotationErrorDeg(m->X_CO, X_CO), 3.0 * m->rotation_sigma_deg + 0.1);
    ++checked;
  }
  EXPECT_GE(checked, 6);
}

TEST(PoseEstimator, RunsReplayExactly) {
  // Const estimator + explicit state: the same inputs give the same outputs, bit for bit.
  const CameraConfig cam = DefaultCamera();
  const SyntheticCamera sc(cam, 2);
  const TagLayout layout = PrismLayout();
  std::vector<std::vector<TagDetection>> frames;
  for (int i = 0; i < 4; ++i)
    frames.push_back(DetectVerified(
        sc.Render(ObjectScene(layout, PrismPoses()[static_cast<std::size_t>(i)])), cam));
  const PoseEstimator estimator(PoseEstimatorConfig{}, cam, layout);
  const auto run = [&]() {
    PoseEstimatorState state;
    std::vector<Eigen::Matrix4d> out;
    for (std::size_t i = 0; i < frames.size(); ++i) {
      const PoseResult r =
          estimator.Estimate(frames[i], static_cast<TimeUs>(i) * 33'333, std::nullopt, &state);
      out.push_back(Measurement(r) ? Measurement(r)->X_CO.matrix() : Eigen::Matrix4d::Zero());
    }
    return out;
  };
  const auto a = run(), b = run();
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i], b[i]);
}

TEST(PoseEstimatorConfig, ParsesAndRejectsBadValues) {
  const auto parse = [](const std::string& yaml) {
    return vfg::ReadFieldsOver(vfg::ConfigNode::LoadString(yaml, "vision.yaml"),
                               PoseEstimatorConfig{});
  };
  const PoseEstimatorConfig c = parse(R"(
max_hamming: 1
min_decision_margin: 40
min_tag_side_px: 16
min_border_distance_px: 4
verify_edges: false
min_edge_support: 0.8
min_edge_contrast: 30
max_edge_offset_px: 0.7
max_edge_residual_px: 0.9
edge_noise_sigmas: 3
max_cell_mismatches: 2
max_tag_reprojection_rms_px: 1.5
max_reprojection_rms_px: 1.2
max_translation_sigma_m: 0.005
max_rotation_sigma_deg: 2
ambiguity_ratio: 4
corner_noise_px: 0.2
max_unresolved_ambiguity_deg: 3
consistency:
  window_s: 0.25
  max_translation_m: 0.03
  max_speed_m_s: 0.5
  max_rotation_deg: 8
  max_angular_speed_deg_s: 90
)");
  EXPECT_EQ(c.max_hamming, 1);
  EXPECT_EQ(c.min_decision_margin, 40.0);
  EXPECT_FALSE(c.verify_edges);
  EXPECT_EQ(c.max_cell_mismatches, 2);
  EXPECT_EQ(c.max_translation_sigma_m, 0.005);
  EXPECT_EQ(c.consistency.window_s, 0.25);
  EXPECT_EQ(c.consistency.max_angular_speed_deg_s, 90.0);
  EXPECT_NO_THROW(parse("{}"));
  for (const std::string bad :
       {"max_hamming: 4", "min_decision_margin: -1", "min_tag_side_px: 2", "min_edge_support: 1.5",
        "max_edge_offset_px: 0", "max_cell_mismatches: -1", "max_reprojection_rms_px: 0",
        "ambiguity_ratio: 0.5", "corner_noise_px: 0", "max_translation_sigma_m: 0",
        "max_unresolved_ambiguity_deg: 200", "consistency: {window_s: -1}",
        "consistency: {max_translation_m: 0}", "consistency: {max_rotation_deg: 181}",
        "consistency: {window: 1}", "gate: 1", "max_hamming: 0.5", "verify_edges: 3"}) {
    EXPECT_THROW(parse(bad), vfg::ConfigError) << bad;
  }
  try {
    parse("consistency:\n  window_s: 0.1\n  max_speed_m_s: -2\n");
    FAIL();
  } catch (const vfg::ConfigError& e) {
    EXPECT_EQ(e.key(), "consistency.max_speed_m_s");
    EXPECT_EQ(e.line(), 3);
  }
  PoseEstimatorConfig bad;
  bad.consistency.max_rotation_deg = 0.0;
  EXPECT_THROW(bad.Validate(), vfg::Error);
  EXPECT_THROW(PoseEstimator(bad, DefaultCamera(), SingleTagLayout(1, 0.1)), vfg::Error);
  EXPECT_THROW(PoseEstimator(PoseEstimatorConfig{}, DefaultCamera(), TagLayout{}), vfg::Error);
}

}  // namespace
}  // namespace vfg::cam::testing
