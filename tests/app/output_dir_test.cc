#include "app/output_dir.h"

#include <gtest/gtest.h>

#include "support/paper_fixture.h"

namespace vfg::app {
namespace {

TEST(StagedOutputDir, NothingAppearsUntilCommitAndOldResultsSurviveAFailure) {
  const auto dir = testing::FreshDir("staging");
  const auto target = dir / "result";
  {
    StagedOutputDir staging(target);
    testing::WriteFile(staging.path() / "summary.json", "old");
    staging.Commit();
  }
  {
    StagedOutputDir staging(target);
    testing::WriteFile(staging.path() / "summary.json", "half");
    EXPECT_EQ(testing::ReadFile(target / "summary.json"), "old");
    // Leaving without Commit (a failed run) discards the staging folder.
  }
  EXPECT_EQ(testing::ReadFile(target / "summary.json"), "old");
  int entries = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) entries += e.exists();
  EXPECT_EQ(entries, 1);  // only "result", no leftovers
  {
    StagedOutputDir staging(target);
    testing::WriteFile(staging.path() / "summary.json", "new");
    staging.Commit();
  }
  EXPECT_EQ(testing::ReadFile(target / "summary.json"), "new");
}

}  // namespace
}  // namespace vfg::app
