// Camera rigs in the loop: two cameras render the tags where cv::projectPoints puts them; a
// record-only camera never gives a measurement (the loop is byte-identical without it); with
// two estimating cameras the pose is lost only on frames where neither camera's mask shows a
// clear tag; the rig's files are checked like any scenario field.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/calib3d.hpp>

#include "camera/opencv_camera.h"
#include "camera/tag_visibility.h"
#include "camera/vision/tag_detector.h"
#include "cosim/camera_view.h"
#include "cosim/episode.h"
#include "cosim/measurement_gate.h"
#include "cosim/scene_builder.h"
#include "support/paper_fixture.h"

namespace vfg::cosim {
namespace {

namespace fs = std::filesystem;

Scenario Fig4WithRig(const std::string& rig, double duration_s) {
  Scenario s = LoadScenario(testing::SourceRoot() / "experiments" / "fig4.yaml",
                            std::vector<std::string>{"cameras=../assets/rigs/" + rig});
  s.duration_s = duration_s;
  return s;
}

TEST(CameraRigs, TwoCamerasRenderTheTagsWhereProjectPointsPutsThem) {
  const Scenario s = Fig4WithRig("two.yaml", 1.0);
  ASSERT_EQ(s.cameras.size(), 2u);
  Episode episode(s);
  episode.Reset();
  episode.StepUntil(0.5);
  for (int camera = 0; camera < 2; ++camera) {
    const CameraSetup& setup = s.cameras[static_cast<std::size_t>(camera)];
    cam::Renderer renderer(setup.camera);
    const RenderedView view = RenderEpisodeView(episode, renderer, camera);
    cam::TagDetector detector(cam::DetectorConfig{});
    std::vector<cam::TagDetection> found;
    ASSERT_TRUE(detector.Detect(view.frame.rgb, &found).ok);
    int compared = 0;
    for (const cam::TagDetection& d : found) {
      const cam::TagPlacement* tag = setup.tags.FindTag(d.id);
      ASSERT_NE(tag, nullptr) << d.id;
      std::vector<cv::Point3d> corners;
      for (const Eigen::Vector3d& c : cam::TagCornersInObject(*tag)) {
        const Eigen::Vector3d p = view.X_CO * c;
        corners.emplace_back(p.x(), p.y(), p.z());
      }
      std::vector<cv::Point2d> uv;
      cv::projectPoints(corners, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0),
                        cam::CameraMatrix(setup.camera.intrinsics),
                        cam::DistortionVector(setup.camera.distortion), uv);
      for (int k = 0; k < 4; ++k)
        EXPECT_LT(cv::norm(uv[k] - d.corners[k]), 0.6) << setup.name << " tag " << d.id;
      ++compared;
    }
    EXPECT_GE(compared, 2) << setup.name << " sees too few tags to check";
    // The two cameras are where their files put them.
    EXPECT_TRUE(view.X_WC.isApprox(setup.camera.mount.pose, 1e-12)) << setup.name;
  }
}

TEST(CameraRigs, ARecordOnlyCameraNeverGivesAMeasurementAndChangesNothing) {
  const Scenario with = Fig4WithRig("two_overview.yaml", 1.0);
  const Scenario without = Fig4WithRig("two.yaml", 1.0);
  ASSERT_EQ(with.cameras.size(), 3u);
  ASSERT_EQ(with.cameras[2].role, CameraRole::kRecord);
  EXPECT_EQ(Episode::TraceColumns(with), Episode::TraceColumns(without));
  Trace a(Episode::TraceColumns(with)), b(Episode::TraceColumns(without));
  int overview_frames = 0;
  EpisodeOutputs out;
  out.trace = &a;
  out.on_frame = [&](const CapturedFrame& f, control::ControlMode) {
    if (f.camera != 2) return;
    ++overview_frames;
    EXPECT_TRUE(std::holds_alternative<cam::Unavailable>(f.result));
    EXPECT_TRUE(f.detections.empty());
    EXPECT_TRUE(f.image.IsWhole(with.cameras[2].camera.intrinsics));
  };
  Episode e_with(with);
  const EpisodeSummary s_with = e_with.Run(out);
  EXPECT_GE(overview_frames, 30);
  ASSERT_EQ(s_with.cameras.size(), 3u);
  EXPECT_EQ(s_with.cameras[2].frames, overview_frames);
  EXPECT_EQ(s_with.cameras[2].valid_frames, 0);
  EXPECT_EQ(s_with.cameras[2].fused_contributions, 0);
  // The estimating cameras' counters do not count it.
  EXPECT_EQ(s_with.camera_frames, s_with.cameras[0].frames + s_with.cameras[1].frames);
  Episode e_without(without);
  EpisodeOutputs out_b;
  out_b.trace = &b;
  out_b.on_frame = [](const CapturedFrame&, control::ControlMode) {};
  e_without.Run(out_b);
  ASSERT_EQ(a.rows(), b.rows());
  for (std::size_t r = 0; r < a.rows(); ++r)
    for (std::size_t c = 0; c < a.columns().size(); ++c)
      ASSERT_EQ(std::isnan(a.at(r, c)) ? 0.0 : a.at(r, c),
                std::isnan(b.at(r, c)) ? 0.0 : b.at(r, c))
          << "row " << r << " column " << a.columns()[c];
  // Without frames asked for, the record-only camera does not even render.
  Episode quiet(with);
  const EpisodeSummary s_quiet = quiet.Run();
  EXPECT_EQ(s_quiet.cameras[2].frames, 0);
  EXPECT_GT(s_quiet.cameras[0].frames, 0);
}

TEST(CameraRigs, AControllerThatReadsTheTruthRunsARigWithoutRenderingIt) {
  Scenario s = Fig4WithRig("two.yaml", 0.5);
  s.controller.variant = "oracle";
  Trace trace(Episode::TraceColumns(s));
  Episode episode(s);
  EpisodeOutputs out;
  out.trace = &trace;
  const EpisodeSummary summary = episode.Run(out);
  ASSERT_EQ(summary.status, RunStatus::kOk) << summary.status_detail;
  EXPECT_EQ(summary.camera_frames, 0);
  ASSERT_GT(trace.rows(), 0u);
  // The cameras did not run: their columns say "no measurement yet".
  const std::size_t column = trace.Column("cam_side_unavailable_reason");
  for (std::size_t r = 0; r < trace.rows(); ++r)
    EXPECT_EQ(trace.at(r, column), EnumCode(Availability::kNoMeasurementYet));
}

struct RigFrame {
  double t_s;
  bool clear;  // some tag fully in view and unoccluded in this camera's mask
};

TEST(CameraRigs, TwoCamerasLoseThePoseOnlyWhereNeitherMaskShowsAClearTag) {
  Scenario s = Fig4WithRig("two.yaml", 8.0);  // the plate covers the front camera ~3.5-7 s
  s.estimation.vision.value.detector.decimate = 1.0;
  Episode episode(s);
  std::vector<std::vector<RigFrame>> frames(2);
  Trace trace(Episode::TraceColumns(s));
  EpisodeOutputs out;
  out.trace = &trace;
  out.depth_and_mask = true;
  out.on_frame = [&](const CapturedFrame& f, control::ControlMode) {
    const CameraSetup& c = s.cameras[static_cast<std::size_t>(f.camera)];
    bool clear = false;
    for (const cam::TagVisibility& v : cam::ComputeTagVisibility(
             c.camera, c.tags, f.X_WC.inverse() * f.X_WO_true, f.image.mask, instance::kObject))
      clear = clear || (v.faces_camera && v.in_frame_fraction > 0.999 &&
                        v.visible_fraction_with_quiet_zone > 0.98);
    frames[static_cast<std::size_t>(f.camera)].push_back({UsToSeconds(f.t_capture_us), clear});
  };
  const EpisodeSummary summary = episode.Run(out);
  ASSERT_EQ(summary.status, RunStatus::kOk) << summary.status_detail;
  ASSERT_EQ(frames[0].size(), frames[1].size());
  // The front camera alone loses the tags behind the plate; the side camera does not.
  int front_covered = 0, both_covered = 0;
  for (std::size_t i = 0; i < frames[0].size(); ++i) {
    front_covered += !frames[0][i].clear;
    both_covered += !frames[0][i].clear && !frames[1][i].clear;
  }
  EXPECT_GE(front_covered, 60);  // > 2 s of frames
  EXPECT_EQ(both_covered, 0);
  double unavailable_s = 0.0;
  for (const auto& [t0, t1] : summary.outage.unavailable_intervals) unavailable_s += t1 - t0;
  EXPECT_LT(unavailable_s, 0.1) << summary.outage.unavailable_intervals.size() << " intervals";
  EXPECT_EQ(summary.switch_count, 0);
  ASSERT_EQ(summary.cameras.size(), 2u);
  EXPECT_GT(summary.cameras[0].fused_contributions, 0);
  EXPECT_GT(summary.cameras[1].fused_contributions, 0);
  // The per-camera columns: the front camera's own reason is a vision reason while it is covered.
  const std::vector<std::string> columns = Episode::TraceColumns(s);
  EXPECT_NE(std::find(columns.begin(), columns.end(), "cam_front_unavailable_reason"),
            columns.end());
  EXPECT_NE(std::find(columns.begin(), columns.end(), "cam_side_tags_used"), columns.end());
}

TEST(CameraRigs, RigFilesAreCheckedLikeScenarioFields) {
  const fs::path dir = testing::FreshDir("rigs");
  const fs::path assets = testing::SourceRoot() / "assets";
  const auto rig = [&](const std::string& name, const std::string& cameras) {
    return testing::WriteFile(dir / name, "cameras:\n" + cameras);
  };
  const std::string front = fmt::format("  - {{name: front, model: {}, tags: {}}}\n",
                                        (assets / "cameras" / "default.yaml").string(),
                                        (assets / "prism_tags.yaml").string());
  const auto error = [&](const fs::path& file) {
    try {
      LoadScenario(testing::SourceRoot() / "experiments" / "fig4.yaml",
                   std::vector<std::string>{"cameras=" + file.string()});
    } catch (const vfg::Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error(rig("twice.yaml", front + front)).find("two cameras are named 'front'"),
            std::string::npos);
  const std::string record = fmt::format("  - {{name: top, role: record, model: {}, tags: {}}}\n",
                                         (assets / "cameras" / "overview.yaml").string(),
                                         (assets / "prism_tags.yaml").string());
  EXPECT_NE(error(rig("none.yaml", record)).find("at least one camera with role: estimate"),
            std::string::npos);
  const std::string other_tags = fmt::format(
      "  - {{name: side, model: {}, tags: {}}}\n", (assets / "cameras" / "side.yaml").string(),
      testing::WriteFile(dir / "tags.yaml", testing::ReadFile(assets / "prism_tags.yaml"))
          .string());
  EXPECT_NE(error(rig("tags.yaml.rig", front + other_tags)).find("the same tagged object"),
            std::string::npos);
  const std::string bad_name = fmt::format("  - {{name: Front Cam, model: {}, tags: {}}}\n",
                                           (assets / "cameras" / "default.yaml").string(),
                                           (assets / "prism_tags.yaml").string());
  EXPECT_NE(error(rig("name.yaml", bad_name)).find("names trace columns"), std::string::npos);
  EXPECT_NE(error(rig("role.yaml", record.substr(0, record.find("role: record")) + "role: watch, " +
                                       record.substr(record.find("model:"))))
                .find("role"),
            std::string::npos);
  EXPECT_NE(error(dir / "missing.yaml").find("missing.yaml"), std::string::npos);
  // Both keys in one file is refused; an override of cameras replaces the file's camera:.
  std::string fig4 = testing::ReadFile(testing::SourceRoot() / "experiments" / "fig4.yaml");
  for (std::size_t at = fig4.find("../assets"); at != std::string::npos;
       at = fig4.find("../assets", at))
    fig4.replace(at, 9, assets.string());
  const fs::path both = testing::WriteFile(
      dir / "both.yaml", fig4 + "cameras: " + (assets / "rigs" / "two.yaml").string() + "\n");
  try {
    LoadScenario(both);
    ADD_FAILURE() << "both camera: and cameras: were accepted";
  } catch (const vfg::Error& e) {
    EXPECT_NE(std::string(e.what()).find("not both"), std::string::npos) << e.what();
  }
  EXPECT_EQ(Fig4WithRig("two.yaml", 1.0).cameras[1].name, "side");
}

}  // namespace
}  // namespace vfg::cosim
