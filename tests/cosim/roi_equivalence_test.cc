// The region of interest and the overlapped camera change nothing the experiment measures: fig4's
// first 15 s (the plate's crossing, the outage from 3.4 to 6.9 s and 8 s of recovery with the
// periodic whole-image checks) with estimation.roi auto, stepped in lockstep with the same run on
// whole images,
// sees every tag the whole image shows inside its region (or captures the whole image), detects
// the same tags at the same corners, and gives the same trace value for value; frameout and
// self_occlusion give the same traces too, and so does a run with camera latency whose captures
// are developed on a second thread.

#include <gtest/gtest.h>

#include <cmath>

#include "cosim/episode.h"
#include "support/episode_fixture.h"

namespace vfg::cosim {
namespace {

using testing::Shipped;
using testing::TraceTo;

Scenario WithRoi(Scenario s, RoiMode mode) {
  s.estimation.roi.mode = mode;
  return s;
}

void ExpectSameTrace(const Trace& a, const Trace& b) {
  ASSERT_EQ(a.rows(), b.rows());
  for (std::size_t r = 0; r < a.rows(); ++r)
    for (std::size_t c = 0; c < a.columns().size(); ++c)
      if (!(std::isnan(a.at(r, c)) && std::isnan(b.at(r, c)))) {
        ASSERT_EQ(a.at(r, c), b.at(r, c)) << "row " << r << " column " << a.columns()[c];
      }
}

void ExpectSameSummary(const EpisodeSummary& a, const EpisodeSummary& b) {
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.outage.unavailable_intervals, b.outage.unavailable_intervals);
  EXPECT_EQ(a.switch_count, b.switch_count);
  EXPECT_EQ(a.valid_frames, b.valid_frames);
  EXPECT_EQ(a.final_position_error_m, b.final_position_error_m);
  EXPECT_EQ(a.final_attitude_error_deg, b.final_attitude_error_deg);
  EXPECT_EQ(a.grasp_kept, b.grasp_kept);
}

TEST(RoiEquivalence, Fig4SeesEveryTagTheWholeImageShows) {
  const Scenario base = Shipped("fig4.yaml", 15.0);
  Episode roi(WithRoi(base, RoiMode::kAuto)), whole(WithRoi(base, RoiMode::kOff));
  Trace roi_trace(Episode::TraceColumns(Scenario{})),
      whole_trace(Episode::TraceColumns(Scenario{}));
  roi.Reset(TraceTo(&roi_trace));
  whole.Reset(TraceTo(&whole_trace));
  std::int64_t compared = 0, regions = 0, tags_in_regions = 0;
  bool running = true;
  while (running) {
    const bool a = roi.Step(), b = whole.Step();
    ASSERT_EQ(a, b);
    running = a;
    const CapturedFrame* f = roi.last_frame();
    const CapturedFrame* g = whole.last_frame();
    if (f == nullptr || f->index < compared) continue;
    ASSERT_NE(g, nullptr);
    ASSERT_EQ(f->index, g->index);
    SCOPED_TRACE(::testing::Message() << "frame " << f->index);
    ++compared;
    ASSERT_TRUE(g->image.IsWhole(base.cameras.front().camera.intrinsics));
    if (f->extent == CaptureExtent::kRegion) {
      ++regions;
      // Every corner of every tag the whole image shows lies inside the region.
      const cv::Rect2d region(f->image.region);
      for (const cam::TagDetection& d : g->detections) {
        ++tags_in_regions;
        for (const cv::Point2d& c : d.corners)
          EXPECT_TRUE(region.contains(c))
              << "tag " << d.id << " corner " << c << " outside " << f->image.region;
      }
    } else {
      EXPECT_TRUE(f->image.IsWhole(base.cameras.front().camera.intrinsics));
    }
    // The same detections, corner for corner.
    ASSERT_EQ(f->detections.size(), g->detections.size());
    for (std::size_t i = 0; i < f->detections.size(); ++i) {
      EXPECT_EQ(f->detections[i].id, g->detections[i].id);
      for (int k = 0; k < 4; ++k)
        EXPECT_EQ(f->detections[i].corners[k], g->detections[i].corners[k]);
    }
    ASSERT_EQ(f->result.index(), g->result.index());
  }
  EXPECT_EQ(compared, 451);
  // Most frames are regions (333 of 451); the rest are the start, the outage and the periodic
  // checks.
  EXPECT_GT(regions, 300);
  EXPECT_GT(tags_in_regions, regions);
  ExpectSameTrace(roi_trace, whole_trace);
  ExpectSameSummary(roi.summary(), whole.summary());
}

TEST(RoiEquivalence, FrameoutAndSelfOcclusionGiveTheSameTraces) {
  for (const char* name : {"frameout.yaml", "self_occlusion.yaml"}) {
    SCOPED_TRACE(name);
    const Scenario base = Shipped(name, 20.0);
    Trace a(Episode::TraceColumns(Scenario{})), b(Episode::TraceColumns(Scenario{}));
    const EpisodeSummary with = Episode(WithRoi(base, RoiMode::kAuto)).Run(TraceTo(&a));
    const EpisodeSummary without = Episode(WithRoi(base, RoiMode::kOff)).Run(TraceTo(&b));
    EXPECT_GT(with.capture_extents.at(CaptureExtent::kRegion), 300);
    ExpectSameTrace(a, b);
    ExpectSameSummary(with, without);
  }
}

TEST(CameraOverlap, LatencyRunIsTheSameDevelopedOnASecondThread) {
  Scenario base = Shipped("fig4.yaml", 8.0);
  base.cameras.front().camera.timing.latency_us = 50000;
  base.estimation.max_measurement_age_s = 0.3;
  base.estimation.overlap_camera = true;
  Scenario serial = base;
  serial.estimation.overlap_camera = false;
  Trace a(Episode::TraceColumns(Scenario{})), b(Episode::TraceColumns(Scenario{}));
  const EpisodeSummary overlapped = Episode(base).Run(TraceTo(&a));
  const EpisodeSummary plain = Episode(serial).Run(TraceTo(&b));
  EXPECT_EQ(overlapped.overlapped_frames, overlapped.camera_frames);
  EXPECT_EQ(plain.overlapped_frames, 0);
  EXPECT_EQ(overlapped.camera_frames, plain.camera_frames);
  EXPECT_EQ(overlapped.capture_extents, plain.capture_extents);
  ExpectSameTrace(a, b);
  ExpectSameSummary(overlapped, plain);
  // Without latency nothing is overlapped.
  Scenario zero = Shipped("fig4.yaml", 1.0);
  zero.estimation.overlap_camera = true;
  EXPECT_EQ(Episode(zero).Run().overlapped_frames, 0);
}

}  // namespace
}  // namespace vfg::cosim
