// Shortened end-to-end runs of the paper's grasp-and-move with the true object pose.

#include "cosim/episode.h"

#include <gtest/gtest.h>

#include <cmath>

#include "support/episode_fixture.h"

namespace vfg::cosim {
namespace {

using testing::Shipped;

TEST(Episode, GroundTruthGraspHoldsAndMovesTowardTheTarget) {
  Episode episode(Shipped("paper_ground_truth.yaml", 12.0));
  Trace trace(Episode::TraceColumns(Scenario{}));
  EpisodeOutputs outputs;
  outputs.trace = &trace;
  const EpisodeSummary s = episode.Run(outputs);
  EXPECT_EQ(s.status, RunStatus::kOk) << s.status_detail;
  EXPECT_TRUE(s.grasp_kept);
  EXPECT_GT(s.min_dr_m, 0.004);
  EXPECT_LT(s.max_dr_m, 0.012);
  EXPECT_EQ(s.slip_steps, 0);
  EXPECT_EQ(s.physics_steps, 24000);  // dt = 0.5 ms
  EXPECT_EQ(trace.rows(), 1201u);     // 100 Hz incl. t = 0 and t = 12 s
  EXPECT_DOUBLE_EQ(trace.at(trace.rows() - 1, trace.Column("t")), 12.0);
  EXPECT_NEAR(trace.at(0, trace.Column("position_error_m")), 0.0611, 1e-3);
  // The errors' envelope shrinks (it oscillates at ~1 Hz while converging; ~23 s to 5 mm/2 deg):
  // max over the first 2 s is 97 mm / 33 deg, over 10..12 s 25 mm / 6.4 deg.
  const auto envelope = [&](const char* column, double t0, double t1) {
    double m = 0;
    for (std::size_t r = 0; r < trace.rows(); ++r) {
      const double t = trace.at(r, 0);
      if (t >= t0 && t <= t1) m = std::max(m, trace.at(r, trace.Column(column)));
    }
    return m;
  };
  EXPECT_LT(envelope("position_error_m", 10, 12), 0.4 * envelope("position_error_m", 0, 2));
  EXPECT_LT(envelope("attitude_error_deg", 10, 12), 0.3 * envelope("attitude_error_deg", 0, 2));
}

TEST(Episode, PrintedTable2DropsThePrism) {
  Episode episode(Shipped("paper_table2.yaml", 4.0));
  const EpisodeSummary s = episode.Run();
  EXPECT_EQ(s.status, RunStatus::kDropped);
  EXPECT_FALSE(s.grasp_kept);
  EXPECT_LT(s.sim_time_s, 3.0);
  EXPECT_NE(s.status_detail.find("out of contact"), std::string::npos);
}

TEST(Episode, ExplodingContactStiffnessIsReportedAsDiverged) {
  Scenario s = Shipped("paper_ground_truth.yaml", 1.0);
  s.physics.contact.stiffness_k = 1e9;  // far too stiff for dt: the integration blows up
  Episode episode(s);
  const EpisodeSummary summary = episode.Run();
  // It blows up (the prism flies off at km/s), which is "diverged" with the reason, not "dropped".
  EXPECT_EQ(summary.status, RunStatus::kDiverged) << summary.status_detail;
  EXPECT_NE(summary.status_detail.find("speed"), std::string::npos) << summary.status_detail;
  EXPECT_LT(summary.sim_time_s, 0.1);
  EXPECT_FALSE(summary.grasp_kept);
  EXPECT_TRUE(std::isfinite(summary.final_position_error_m));
}

TEST(Episode, AbsurdGainIsReportedAsDivergedWithTheReason) {
  Scenario s = Shipped("paper_ground_truth.yaml", 1.0);
  s.controller.K_p = 1e300;  // u is finite but absurd from the first update
  Episode episode(s);
  const EpisodeSummary summary = episode.Run();
  EXPECT_EQ(summary.status, RunStatus::kDiverged) << summary.status_detail;
  EXPECT_FALSE(summary.status_detail.empty());
  EXPECT_LT(summary.sim_time_s, 0.01);
}

}  // namespace
}  // namespace vfg::cosim
