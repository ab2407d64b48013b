// `vfgrasp render` end to end.

#include "app/render_command.h"

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <regex>

#include "core/error.h"
#include "support/paper_fixture.h"

namespace vfg::app {
namespace {

std::filesystem::path ScenarioCopy(const std::filesystem::path& dir,
                                   const std::string& extra = "") {
  std::string text =
      testing::ReadFile(testing::SourceRoot() / "experiments" / "paper_ground_truth.yaml");
  text = std::regex_replace(text, std::regex("\\.\\./assets/"),
                            (testing::SourceRoot() / "assets").string() + "/");
  return testing::WriteFile(dir / "scenario.yaml", text + extra);
}

TEST(RenderCommand, WritesImagesAndTagVisibility) {
  const auto dir = testing::FreshDir("render_ok");
  RenderOptions options;
  options.scenario = ScenarioCopy(dir);
  options.at_s = 0.5;
  options.out = dir / "out";
  options.quiet = true;
  EXPECT_EQ(RenderCommand(options), 0);
  const cv::Mat rgb = cv::imread((dir / "out" / "rgb.png").string(), cv::IMREAD_UNCHANGED);
  const cv::Mat ids = cv::imread((dir / "out" / "mask_ids.png").string(), cv::IMREAD_UNCHANGED);
  EXPECT_EQ(rgb.type(), CV_8UC3);
  EXPECT_EQ(rgb.cols, 640);
  EXPECT_EQ(ids.type(), CV_16UC1);
  EXPECT_GT(cv::countNonZero(ids == 1), 5000);  // the prism is in view
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "depth.png"));
  EXPECT_TRUE(std::filesystem::exists(dir / "out" / "mask.png"));
  const auto info = nlohmann::json::parse(testing::ReadFile(dir / "out" / "render.json"));
  EXPECT_DOUBLE_EQ(info["t_s"].get<double>(), 0.5);
  EXPECT_EQ(info["tags"].size(), 8u);
  EXPECT_EQ(info["instance_ids"]["1"], "object");
}

TEST(RenderCommand, RejectsAScenarioWithoutCameraAndATimeOutsideTheRun) {
  const auto dir = testing::FreshDir("render_bad");
  std::string text = testing::ReadFile(ScenarioCopy(dir));
  text = text.substr(0, text.find("\ncamera:"));
  RenderOptions options;
  options.scenario = testing::WriteFile(dir / "no_camera.yaml", text);
  options.out = dir / "out";
  EXPECT_THROW(RenderCommand(options), vfg::ConfigError);
  options.scenario = ScenarioCopy(dir);
  options.at_s = 1000;
  EXPECT_THROW(RenderCommand(options), vfg::Error);
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
}

}  // namespace
}  // namespace vfg::app
