// The steppable episode: Step/StepUntil give the run Run() gives, the state can be read between
// steps, and controllers and estimators registered by a user run in a real episode.

#include <gtest/gtest.h>

#include <deque>

#include "control/controller_registry.h"
#include "core/error.h"
#include "cosim/episode.h"
#include "cosim/estimator.h"
#include "support/episode_fixture.h"

namespace vfg::cosim {
namespace {

using testing::TraceTo;

using testing::Shipped;

void ExpectSameTrace(const Trace& a, const Trace& b) {
  ASSERT_EQ(a.rows(), b.rows());
  for (std::size_t r = 0; r < a.rows(); ++r)
    for (std::size_t c = 0; c < a.columns().size(); ++c) {
      const double x = a.at(r, c), y = b.at(r, c);
      if (std::isnan(x) && std::isnan(y)) continue;
      ASSERT_EQ(x, y) << "row " << r << ", column " << a.columns()[c];
    }
}

TEST(EpisodeStepping, StepUntilGivesTheRunThatRunGives) {
  const Scenario sc = Shipped("fig4.yaml", 0.6);
  Trace run_trace(Episode::TraceColumns(Scenario{})), step_trace(Episode::TraceColumns(Scenario{}));
  Episode whole(sc);
  const EpisodeSummary s = whole.Run(TraceTo(&run_trace));

  Episode stepped(sc);
  stepped.Reset(TraceTo(&step_trace));
  EXPECT_EQ(stepped.time_s(), 0.0);
  EXPECT_EQ(stepped.last_frame(), nullptr);
  EXPECT_TRUE(stepped.StepUntil(0.3));
  EXPECT_NEAR(stepped.time_s(), 0.3, 1e-12);
  // Between steps: the camera has delivered frames, the controller drives the object.
  ASSERT_NE(stepped.last_frame(), nullptr);
  EXPECT_GE(stepped.last_frame()->index, 8);
  ASSERT_TRUE(stepped.last_measurement().has_value());
  EXPECT_TRUE(stepped.last_measurement()->valid);
  EXPECT_EQ(stepped.availability().state, Availability::kAvailable);
  EXPECT_EQ(stepped.controller_state().mode, control::ControlMode::kObject);
  EXPECT_EQ(stepped.control_output().torques.u.size(), 18);
  EXPECT_EQ(stepped.contacts().size(), 3u);
  EXPECT_EQ(stepped.summary().physics_steps, 600);  // 0.3 s at dt 0.5 ms
  EXPECT_NEAR(stepped.summary().sim_time_s, 0.3, 1e-12);
  EXPECT_GT(stepped.contacts()[0].dr, 0.0);
  // The last frame's estimate against the truth at its mid-exposure.
  const CapturedFrame& f = *stepped.last_frame();
  ASSERT_NE(cam::Measurement(f.result), nullptr);
  EXPECT_LT((cam::Measurement(f.result)->X_WO->translation() - f.X_WO_true.translation()).norm(),
            0.005);
  while (stepped.Step()) {
  }
  EXPECT_TRUE(stepped.done());
  EXPECT_FALSE(stepped.Step());
  ExpectSameTrace(run_trace, step_trace);
  EXPECT_EQ(stepped.summary().physics_steps, s.physics_steps);
  EXPECT_EQ(stepped.summary().camera_frames, s.camera_frames);
}

TEST(EpisodeStepping, ResetStartsTheSameRunOver) {
  Episode episode(Shipped("fig4.yaml", 0.3));
  Trace first(Episode::TraceColumns(Scenario{})), second(Episode::TraceColumns(Scenario{}));
  episode.Reset(TraceTo(&first));
  ASSERT_TRUE(episode.StepUntil(0.2));
  episode.Reset(TraceTo(&second));  // mid-run: the world and the camera start over
  EXPECT_EQ(episode.time_s(), 0.0);
  while (episode.Step()) {
  }
  Trace whole(Episode::TraceColumns(Scenario{}));
  Episode(Shipped("fig4.yaml", 0.3)).Run(TraceTo(&whole));
  ExpectSameTrace(whole, second);
}

TEST(EpisodeStepping, ReadingBeforeResetIsAClearError) {
  Episode e(Shipped("paper_ground_truth.yaml", 0.1));
  EXPECT_THROW(e.Step(), vfg::Error);
  EXPECT_THROW(e.summary(), vfg::Error);
}

// Forwards to the paper's controller and counts its updates.
class CountingPaper final : public control::Controller {
 public:
  CountingPaper(const control::ControllerContext& c, int* calls)
      : inner_(control::MakeController("paper", c)), calls_(calls) {}
  control::ControlOutput Compute(const control::ControlInput& in,
                                 control::ControllerState* state) const override {
    ++*calls_;
    return inner_->Compute(in, state);
  }

 private:
  std::unique_ptr<control::Controller> inner_;
  int* calls_;
};

TEST(EpisodeStepping, ARegisteredControllerRunsInARealEpisode) {
  int calls = 0;
  control::RegisterController({"counting_paper", "the paper's, counted",
                               control::PoseSource::kEstimator,
                               [&calls](const control::ControllerContext& c) {
                                 return std::make_unique<CountingPaper>(c, &calls);
                               }});
  Scenario paper = Shipped("frameout.yaml", 4.0);
  Scenario counted = paper;
  counted.controller.variant = "counting_paper";
  Trace a(Episode::TraceColumns(Scenario{})), b(Episode::TraceColumns(Scenario{}));
  const EpisodeSummary sa = Episode(paper).Run(TraceTo(&a));
  const EpisodeSummary sb = Episode(counted).Run(TraceTo(&b));
  ExpectSameTrace(a, b);
  EXPECT_EQ(sb.controller, "counting_paper");
  // One call per control update, one more per object <-> virtual-frame switch (the torque probe).
  EXPECT_EQ(calls, sb.control_steps + sb.switch_count);
  EXPECT_EQ(sa.switch_count, sb.switch_count);
}

// The true pose of `delay` frames ago: the oracle's frames, late.
class DelayedTruth final : public Estimator {
 public:
  explicit DelayedTruth(std::size_t delay) : delay_(delay) {}
  Estimate Process(const CapturedFrame& frame) override {
    seen_.push_back(frame.X_WO_true);
    if (seen_.size() <= delay_)
      return {
          cam::Unavailable{frame.t_capture_us, cam::UnavailableReason::kNoTag, "warming up", {}},
          {},
          0.0,
          0.0};
    cam::ObjectPoseMeasurement m;
    m.t_capture_us = frame.t_capture_us;
    m.X_WO = seen_.front();
    m.X_CO = frame.X_WC.inverse() * seen_.front();
    seen_.pop_front();
    return {m, {}, 0.0, 0.0};
  }

 private:
  std::size_t delay_;
  std::deque<Eigen::Isometry3d> seen_;
};

TEST(EpisodeStepping, ARegisteredEstimatorReplacesTheVision) {
  RegisterEstimator({"delayed_truth_3", "truth, three frames late",
                     [](const EstimatorContext&) { return std::make_unique<DelayedTruth>(3); }});
  Scenario sc = Shipped("fig4.yaml", 1.0);
  sc.estimation.estimator = "delayed_truth_3";
  Episode episode(sc);
  std::vector<Eigen::Isometry3d> truth;  // per frame
  std::vector<CapturedFrame> frames;
  EpisodeOutputs out;
  out.on_frame = [&](const CapturedFrame& f, control::ControlMode) {
    truth.push_back(f.X_WO_true);
    frames.push_back(f);
  };
  const EpisodeSummary s = episode.Run(out);
  ASSERT_GE(frames.size(), 20u);
  EXPECT_EQ(s.camera_frames, static_cast<std::int64_t>(frames.size()));
  EXPECT_EQ(s.valid_frames, s.camera_frames - 3);
  EXPECT_EQ(s.unavailable_reasons.at(cam::UnavailableReason::kNoTag), 3);
  for (std::size_t i = 3; i < frames.size(); ++i) {
    const cam::ObjectPoseMeasurement* m = cam::Measurement(frames[i].result);
    ASSERT_NE(m, nullptr) << i;
    EXPECT_TRUE(m->X_WO->isApprox(truth[i - 3], 1e-15)) << i;
  }
  EXPECT_EQ(s.status, RunStatus::kOk) << s.status_detail;
}

TEST(EpisodeStepping, TheOracleEstimatorMeasuresTheTruthOnTheCamerasClock) {
  Scenario sc = Shipped("fig4.yaml", 0.5);
  sc.estimation.estimator = "oracle";
  Episode episode(sc);
  episode.Reset();
  ASSERT_TRUE(episode.StepUntil(0.4));
  const CapturedFrame* f = episode.last_frame();
  ASSERT_NE(f, nullptr);
  const cam::ObjectPoseMeasurement* m = cam::Measurement(f->result);
  ASSERT_NE(m, nullptr);
  EXPECT_TRUE(m->X_WO->isApprox(f->X_WO_true, 1e-15));
  EXPECT_EQ(episode.availability().state, Availability::kAvailable);
}

TEST(EpisodeStepping, ConfigsBuiltInCodeAreValidated) {
  const auto refused = [](Scenario s, const std::string& expected) {
    try {
      Episode e(s);
      ADD_FAILURE() << "accepted; expected " << expected;
    } catch (const vfg::Error& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  };
  const Scenario base = Shipped("fig4.yaml", 1.0);
  Scenario s = base;
  s.termination.position_tolerance_m = -1;
  refused(s, "termination.position_tolerance_m = -1: must be > 0 m");
  s = base;
  s.physics.dt_s = 0.5;
  refused(s, "physics.dt_s = 0.5: must be in [1e-6, 0.01] s");
  s = base;
  s.controller.variant = "no_such_controller";
  refused(s, "controller.variant must be a registered controller");
  s = base;
  s.estimation.estimator = "no_such_estimator";
  refused(s, "estimation.estimator must be a registered estimator");
  s = base;
  s.output.trace_rate_hz = 5000;
  refused(s, "output.trace_rate_hz must be in (0, controller.rate_hz]");
  s = base;
  s.physics.contact.friction_mu = 0;
  refused(s, "contact.friction_mu = 0: must be > 0 (rolling needs friction)");
  s = base;
  s.initial.object_rotation(0, 0) = 2;
  refused(s, "initial_state.object_rotation must be a rotation matrix");
  s = base;
  s.cameras.clear();
  refused(s, "occluders need a camera");
  s.occluders.clear();
  refused(s, "controller variant 'paper' needs the pose from a camera");
  // A controller given in code is held to the same rule (one reading the estimator without a
  // camera crashed in the measurement gate).
  s.controller.variant = "oracle";
  EpisodePlugins plugins;
  plugins.controller = *control::FindController("paper");
  try {
    Episode e(s, plugins);
    ADD_FAILURE() << "a plug-in controller reading the estimator ran without a camera";
  } catch (const vfg::ConfigError& e) {
    EXPECT_EQ(e.key(), "controller");
    EXPECT_EQ(e.reason(), "variant 'paper' needs the pose from a camera: add a camera: section");
  }
  plugins.controller = *control::FindController("oracle");
  Episode reads_truth(s, plugins);
  reads_truth.Reset();
  EXPECT_TRUE(reads_truth.StepUntil(0.01));
}

}  // namespace
}  // namespace vfg::cosim
