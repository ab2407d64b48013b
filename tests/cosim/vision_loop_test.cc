// The closed loop end to end: the pose becomes unavailable exactly while the rendered instance
// mask shows the tags covered (the loss comes from what the camera sees, nothing scripted).

#include <gtest/gtest.h>

#include "camera/tag_visibility.h"
#include "cosim/episode.h"
#include "cosim/scene_builder.h"
#include "support/paper_fixture.h"

namespace vfg::cosim {
namespace {

struct FrameTruth {
  double t_s;
  bool tags_covered;  // no tag of the layout (with its white quiet zone) is in view and unoccluded
};

TEST(VisionLoop, UnavailableIntervalMatchesTheFramesWhoseMaskShowsTheTagsCovered) {
  Scenario s = LoadScenario(testing::SourceRoot() / "experiments" / "fig4.yaml");
  s.duration_s = 8.0;  // the plate crosses the line of sight between ~3.5 s and ~7 s
  // Quads on the full image: at decimate 2 the foreshortened bottom-face tag (~50 x 30 px) is
  // missed in every other frame even when fully visible, which would blur the comparison.
  s.estimation.vision.value.detector.decimate = 1.0;
  Episode episode(s);
  std::vector<FrameTruth> frames;
  EpisodeOutputs out;
  out.depth_and_mask = true;
  out.on_frame = [&](const CapturedFrame& f, control::ControlMode) {
    const auto visibility =
        cam::ComputeTagVisibility(s.cameras.front().camera, s.cameras.front().tags,
                                  f.X_WC.inverse() * f.X_WO_true, f.image.mask, instance::kObject);
    bool any_clear = false;
    for (const cam::TagVisibility& v : visibility)
      any_clear = any_clear || (v.faces_camera && v.in_frame_fraction > 0.999 &&
                                v.visible_fraction_with_quiet_zone > 0.98);
    frames.push_back({UsToSeconds(f.t_capture_us), !any_clear});
  };
  const EpisodeSummary summary = episode.Run(out);
  ASSERT_EQ(summary.status, RunStatus::kOk) << summary.status_detail;
  EXPECT_TRUE(summary.grasp_kept);

  // The covered interval from the masks: first covered frame .. first clear frame after it.
  double covered_from = -1, covered_to = -1;
  for (const FrameTruth& f : frames) {
    if (f.tags_covered && covered_from < 0) covered_from = f.t_s;
    if (!f.tags_covered && covered_from >= 0 && covered_to < 0) covered_to = f.t_s;
  }
  ASSERT_GT(covered_from, 2.0);
  ASSERT_GT(covered_to, covered_from + 1.0);
  // The camera's reported availability, the controller's view: one outage, matching it.
  ASSERT_EQ(summary.outage.unavailable_intervals.size(), 1u);
  const auto [t0, t1] = summary.outage.unavailable_intervals[0];
  const double frame_period = 1.0 / s.cameras.front().camera.timing.fps;
  const double latency = UsToSeconds(s.cameras.front().camera.timing.latency_us);
  const double tolerance = frame_period + latency + 1.0 / s.controller.rate_hz;
  EXPECT_NEAR(t0, covered_from, tolerance);
  EXPECT_NEAR(t1, covered_to, tolerance);
  EXPECT_EQ(summary.switch_count, 2);
  EXPECT_LT(summary.outage.max_loss_torque_jump_ratio, 0.05);
}

}  // namespace
}  // namespace vfg::cosim
