// The joint fit over several cameras: on renders of the prism from two viewpoints with exact
// ground truth it beats each camera alone; each view's outcome says what it gave; a view whose
// corners disagree with the others is dropped; one view alone, its tags weighted equally, gives
// the single-camera pose.
#include "camera/vision/multi_view_pose.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>

#include "camera/vision/tag_detector.h"
#include "camera/vision/tag_verifier.h"
#include "synthetic_scene.h"
#include "vision_test_support.h"

namespace vfg::cam::testing {
namespace {

// A camera of the test's rig: its pose in the world and the image it takes of the object.
struct TestView {
  Eigen::Isometry3d X_WC;
  std::vector<TagDetection> detections;
};

TestView Shoot(const SyntheticCamera& sc, const TagLayout& layout, const Eigen::Isometry3d& X_WC,
               const Eigen::Isometry3d& X_WO) {
  return {X_WC, DetectVerified(sc.Render(ObjectScene(layout, X_WC.inverse() * X_WO)), sc.camera())};
}

PoseView ToPoseView(const PoseEstimator& e, const TestView& v) {
  return {v.X_WC, e.intrinsics(), e.GateTags(v.detections, 0)};
}

// Camera B: camera A (at the world origin) swung by `angle` about the object's vertical.
Eigen::Isometry3d SwungCamera(const Eigen::Vector3d& target, double angle) {
  const Eigen::Vector3d eye = target + ExpSO3(Eigen::Vector3d(0, angle, 0)) * (-target);
  return LookAt(eye, target, Eigen::Vector3d(0, -1, 0));
}

double Mean(const std::vector<double>& v) {
  return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

TEST(MultiViewPose, TwoViewsOfThePrismBeatEachViewAlone) {
  const CameraConfig cam = DefaultCamera();
  const SyntheticCamera sc(cam, 4);
  const TagLayout layout = PrismLayout();
  const PoseEstimator estimator(PoseEstimatorConfig{}, cam, layout);
  std::vector<double> err_a, err_b, err_ab, rot_a, rot_b, rot_ab;
  for (const Eigen::Isometry3d& X_WO : PrismPoses()) {
    const Eigen::Isometry3d X_WA = Eigen::Isometry3d::Identity();
    const Eigen::Isometry3d X_WB = SwungCamera(X_WO.translation(), 1.1);
    const TestView a = Shoot(sc, layout, X_WA, X_WO), b = Shoot(sc, layout, X_WB, X_WO);
    PoseEstimatorState sa, sb, sab;
    const PoseResult ra = estimator.Estimate(a.detections, 0, X_WA, &sa);
    const PoseResult rb = estimator.Estimate(b.detections, 0, X_WB, &sb);
    const std::vector<PoseView> views = {ToPoseView(estimator, a), ToPoseView(estimator, b)};
    const MultiViewPose rab = EstimateMultiView(PoseEstimatorConfig{}, views, 0, &sab);
    const ObjectPoseMeasurement *ma = Measurement(ra), *mb = Measurement(rb),
                                *mab = Measurement(rab.result);
    if (!ma || !mb) continue;  // the joint fit is compared where both cameras alone see it
    ASSERT_NE(mab, nullptr) << std::get<Unavailable>(rab.result).detail;
    ASSERT_TRUE(mab->X_WO.has_value());
    EXPECT_FALSE(rab.views[0].tag_ids.empty());
    EXPECT_FALSE(rab.views[1].tag_ids.empty());
    EXPECT_LT(mab->reprojection_rms_px, 0.5);
    EXPECT_TRUE((views[0].X_WC * mab->X_CO).matrix().isApprox(mab->X_WO->matrix(), 1e-9));
    err_a.push_back(TranslationErrorMm(*ma->X_WO, X_WO));
    err_b.push_back(TranslationErrorMm(*mb->X_WO, X_WO));
    err_ab.push_back(TranslationErrorMm(*mab->X_WO, X_WO));
    rot_a.push_back(RotationErrorDeg(*ma->X_WO, X_WO));
    rot_b.push_back(RotationErrorDeg(*mb->X_WO, X_WO));
    rot_ab.push_back(RotationErrorDeg(*mab->X_WO, X_WO));
  }
  ASSERT_GE(err_ab.size(), 8u);
  std::printf(
      "[ fusion   ] %zu poses, mean error A %.3f mm %.4f deg, B %.3f mm %.4f deg, "
      "A+B %.3f mm %.4f deg\n",
      err_ab.size(), Mean(err_a), Mean(rot_a), Mean(err_b), Mean(rot_b), Mean(err_ab),
      Mean(rot_ab));
  EXPECT_LT(Mean(err_ab), std::min(Mean(err_a), Mean(err_b)));
  EXPECT_LT(Mean(rot_ab), std::min(Mean(rot_a), Mean(rot_b)));
}

// Exact corners of a layout tag as a camera at X_WC sees the object at X_WO.
TagDetection Exact(const TagLayout& layout, int id, const SyntheticCamera& sc,
                   const Eigen::Isometry3d& X_WC, const Eigen::Isometry3d& X_WO) {
  const TagPlacement* tag = layout.FindTag(id);
  TagDetection d;
  d.id = id;
  d.decision_margin = 150.0;
  const std::array<Eigen::Vector3d, 4> c = TagCornersInObject(*tag);
  for (int k = 0; k < 4; ++k) d.corners[k] = sc.Project(X_WC.inverse() * X_WO * c[k]);
  d.centre = sc.Project(X_WC.inverse() * X_WO * tag->X_OT.translation());
  d.edge.verified = true;
  d.edge.support = 1.0;
  d.edge.contrast = 200.0;
  return d;
}

TEST(MultiViewPose, AViewThatDisagreesIsDroppedAndEachViewSaysWhatItGave) {
  const CameraConfig cam = DefaultCamera();
  const SyntheticCamera sc(cam, 1);
  const TagLayout layout = PrismLayout();
  const PoseEstimator estimator(PoseEstimatorConfig{}, cam, layout);
  const Eigen::Isometry3d X_WO = PrismPoses()[2];
  const Eigen::Isometry3d X_WA = Eigen::Isometry3d::Identity();
  std::vector<int> seen;
  for (const TagDetection& d : DetectVerified(sc.Render(ObjectScene(layout, X_WO)), cam))
    seen.push_back(d.id);
  ASSERT_GE(seen.size(), 2u);
  TestView a{X_WA, {}};
  for (const int id : seen) a.detections.push_back(Exact(layout, id, sc, X_WA, X_WO));
  // View B believes it is 3 cm from where it took its image: its one tag cannot agree.
  Eigen::Isometry3d X_WB_true = Eigen::Isometry3d::Identity();
  X_WB_true.translation() = Eigen::Vector3d(0.01, 0.0, 0.0);
  TestView b{X_WB_true, {Exact(layout, seen[0], sc, X_WB_true, X_WO)}};
  b.X_WC.translation().x() += 0.03;
  const TestView nothing{X_WA, {}};
  const std::vector<PoseView> views = {ToPoseView(estimator, a), ToPoseView(estimator, b),
                                       ToPoseView(estimator, nothing)};
  PoseEstimatorState state;
  const MultiViewPose r = EstimateMultiView(PoseEstimatorConfig{}, views, 0, &state);
  const ObjectPoseMeasurement* m = Measurement(r.result);
  ASSERT_NE(m, nullptr) << std::get<Unavailable>(r.result).detail;
  EXPECT_LT(TranslationErrorMm(*m->X_WO, X_WO), 1e-3);
  EXPECT_EQ(r.views[0].tag_ids.size(), seen.size());
  EXPECT_LT(r.views[0].rms_px, 1e-3);
  EXPECT_TRUE(r.views[1].tag_ids.empty());
  EXPECT_EQ(r.views[1].reason, UnavailableReason::kReprojectionError);
  EXPECT_TRUE(r.views[2].tag_ids.empty());
  EXPECT_EQ(r.views[2].reason, UnavailableReason::kNoTag);
  ASSERT_EQ(m->rejected.size(), 1u);
  EXPECT_EQ(m->rejected[0].reason, UnavailableReason::kReprojectionError);
  EXPECT_EQ(state.accepted, 1);
  // No view with a tag: the worst of the views' reasons, nothing accepted.
  const std::vector<PoseView> none = {ToPoseView(estimator, nothing),
                                      ToPoseView(estimator, nothing)};
  const MultiViewPose empty = EstimateMultiView(PoseEstimatorConfig{}, none, 0, &state);
  ASSERT_TRUE(std::holds_alternative<Unavailable>(empty.result));
  EXPECT_EQ(std::get<Unavailable>(empty.result).reason, UnavailableReason::kNoTag);
  EXPECT_EQ(state.accepted, 1);
}

TEST(MultiViewPose, OneViewGivesTheSingleCameraPose) {
  const CameraConfig cam = DefaultCamera();
  const SyntheticCamera sc(cam, 4);
  const TagLayout layout = PrismLayout();
  const PoseEstimator estimator(PoseEstimatorConfig{}, cam, layout);
  int compared = 0;
  for (const Eigen::Isometry3d& X_WO : PrismPoses()) {
    const Eigen::Isometry3d X_WC = SwungCamera(X_WO.translation(), 0.3);
    const TestView v = Shoot(sc, layout, X_WC, X_WO);
    PoseEstimatorState s1, s2;
    const PoseResult single = estimator.Estimate(v.detections, 0, X_WC, &s1);
    std::vector<PoseView> views = {ToPoseView(estimator, v)};
    // Equal weights (the joint fit weighs each tag by the noise its verifier saw; the single
    // camera's fit does not): then the two minimise the same sum. The precision uses the
    // largest edge noise in both, so every tag gets that one.
    double noise = 0.0;
    for (const GatedTag& t : views[0].gated.tags) noise = std::max(noise, t.edge_noise_px);
    for (GatedTag& t : views[0].gated.tags) t.edge_noise_px = noise, t.corner_offset_px = 0.0;
    const MultiViewPose joint = EstimateMultiView(PoseEstimatorConfig{}, views, 0, &s2);
    ASSERT_EQ(single.index(), joint.result.index());
    const ObjectPoseMeasurement *a = Measurement(single), *b = Measurement(joint.result);
    if (!a) {
      EXPECT_EQ(std::get<Unavailable>(single).reason, std::get<Unavailable>(joint.result).reason);
      continue;
    }
    ++compared;
    EXPECT_EQ(a->tag_ids, b->tag_ids);
    EXPECT_LT(TranslationErrorMm(*a->X_WO, *b->X_WO), 1e-3);
    EXPECT_LT(RotationErrorDeg(*a->X_WO, *b->X_WO), 1e-4);
    EXPECT_NEAR(a->reprojection_rms_px, b->reprojection_rms_px, 1e-6);
    EXPECT_NEAR(a->translation_sigma_m, b->translation_sigma_m, 1e-9);
  }
  EXPECT_GE(compared, 12);
}

}  // namespace
}  // namespace vfg::cam::testing
