// `vfgrasp status` of a sweep folder: an episode's state comes from its summary's parsed run
// status (RunStatus), not from comparing the raw JSON text.

#include "app/status_command.h"

#include <gtest/gtest.h>

#include <string>

#include "support/paper_fixture.h"

namespace vfg::app {
namespace {

namespace fs = std::filesystem;

// An episode folder of the sweep holding `id` with summary.json `summary`.
void AddEpisode(const fs::path& dir, const std::string& id, const std::string& summary) {
  const fs::path episode = dir / "episodes" / id;
  fs::create_directories(episode);
  testing::WriteFile(episode / "params.json", R"({"id": ")" + id + R"("})");
  testing::WriteFile(episode / "summary.json", summary);
}

TEST(StatusCommandTest, EpisodesCountByTheirParsedRunStatus) {
  const fs::path dir = testing::FreshDir("status_sweep");
  testing::WriteFile(dir / "sweep.json",
                     R"({"name": "s", "episodes": ["ok", "dropped", "error", "odd", "gone"]})");
  AddEpisode(dir, "ok", R"({"status": "ok"})");
  AddEpisode(dir, "dropped", R"({"status": "dropped"})");
  AddEpisode(dir, "error", R"({"status": "error"})");
  AddEpisode(dir, "odd", R"({"status": "errors"})");  // no RunStatus: no result
  ::testing::internal::CaptureStdout();
  const int code = StatusCommand({dir});
  const std::string out = ::testing::internal::GetCapturedStdout();
  EXPECT_EQ(code, 1);
  EXPECT_NE(out.find("5 episodes: 2 done, 1 failed, 2 missing"), std::string::npos) << out;
  EXPECT_NE(out.find("failed (list positions): 2\n"), std::string::npos) << out;
  EXPECT_NE(out.find("key 'status' must be one of ok | diverged | dropped | error, got 'errors'"),
            std::string::npos)
      << out;
}

TEST(StatusCommandTest, AFolderWhoseEpisodesAreAllDoneExitsZero) {
  const fs::path dir = testing::FreshDir("status_done");
  testing::WriteFile(dir / "sweep.json", R"({"name": "s", "episodes": ["a"]})");
  AddEpisode(dir, "a", R"({"status": "diverged"})");
  ::testing::internal::CaptureStdout();
  EXPECT_EQ(StatusCommand({dir}), 0);
  EXPECT_NE(::testing::internal::GetCapturedStdout().find("1 done, 0 failed, 0 missing"),
            std::string::npos);
}

}  // namespace
}  // namespace vfg::app
