// Auto-exposure in the loop: in a dim scene the gain rises and the tags are seen on more frames
// than without it; with it on, regions of interest still give exactly the whole-image run.

#include <gtest/gtest.h>

#include <cmath>

#include "cosim/episode.h"
#include "support/paper_fixture.h"

namespace vfg::cosim {
namespace {

Scenario DimFig4(bool auto_exposure, const std::string& roi) {
  std::vector<std::string> o = {"duration_s=3", "scene.light_intensity=0.1",
                                "scene.fill_light_intensity=0", "scene.ambient=0.15",
                                "estimation.roi.mode=" + roi};
  if (auto_exposure) o.push_back("camera.realism.auto_exposure.enabled=true");
  return LoadScenario(testing::SourceRoot() / "experiments" / "fig4.yaml", o);
}

struct Stepped {
  EpisodeSummary summary;
  Trace trace;
  std::vector<double> gains;  // per completed frame
};

Stepped Step(const Scenario& s) {
  Stepped r{{}, Trace(Episode::TraceColumns(s)), {}};
  Episode e(s);
  EpisodeOutputs out;
  out.trace = &r.trace;
  e.Reset(out);
  std::int64_t seen = -1;
  while (e.Step()) {
    const CapturedFrame* f = e.last_frame();
    if (f && f->index != seen) r.gains.push_back(f->gain), seen = f->index;
  }
  r.summary = e.summary();
  return r;
}

TEST(AutoExposureLoop, DimSceneIsSeenOnMoreFramesAndRegionsStayExact) {
  const Stepped off = Step(DimFig4(false, "auto"));
  const Stepped on = Step(DimFig4(true, "auto"));
  std::printf(
      "[ exposure ] valid frames %lld of %lld without, %lld of %lld with auto-exposure; "
      "last gain %.2f\n",
      static_cast<long long>(off.summary.valid_frames),
      static_cast<long long>(off.summary.camera_frames),
      static_cast<long long>(on.summary.valid_frames),
      static_cast<long long>(on.summary.camera_frames), on.gains.back());
  for (const double g : off.gains) EXPECT_EQ(g, 1.0);
  EXPECT_GT(on.gains.back(), 1.5);
  EXPECT_GT(on.summary.valid_frames, off.summary.valid_frames + 10);
  // Regions of interest off: the same run, byte for byte.
  const Stepped whole = Step(DimFig4(true, "off"));
  EXPECT_EQ(whole.gains, on.gains);
  ASSERT_EQ(whole.trace.rows(), on.trace.rows());
  for (std::size_t r = 0; r < on.trace.rows(); ++r)
    for (std::size_t c = 0; c < on.trace.columns().size(); ++c) {
      const double a = on.trace.at(r, c), b = whole.trace.at(r, c);
      ASSERT_TRUE(a == b || (std::isnan(a) && std::isnan(b)))
          << "row " << r << " column " << on.trace.columns()[c];
    }
}

}  // namespace
}  // namespace vfg::cosim
