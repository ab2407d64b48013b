#include "run/output_dir.h"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <climits>
#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.h"
#include "support/paper_fixture.h"

namespace vfg::run {
namespace {

namespace fs = std::filesystem;

const OutputKind kRun{"run", "manifest.json"};

// The error message of `f`, or "" if it did not throw vfg::Error.
template <typename F>
std::string ErrorOf(F&& f) {
  try {
    f();
  } catch (const vfg::Error& e) {
    return e.what();
  }
  return "";
}

TEST(StagedOutputDir, NothingAppearsUntilCommitAndOldResultsSurviveAFailure) {
  const auto dir = testing::FreshDir("staging");
  const auto target = dir / "result";
  {
    StagedOutputDir staging(target, kRun);
    testing::WriteFile(staging.path() / "summary.json", "old");
    staging.Commit();
  }
  {
    StagedOutputDir staging(target, kRun);
    testing::WriteFile(staging.path() / "summary.json", "half");
    EXPECT_EQ(testing::ReadFile(target / "summary.json"), "old");
    // Leaving without Commit (a failed run) discards the staging folder.
  }
  EXPECT_EQ(testing::ReadFile(target / "summary.json"), "old");
  int entries = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) entries += e.exists();
  EXPECT_EQ(entries, 1);  // only "result", no leftovers
  {
    StagedOutputDir staging(target, kRun);
    testing::WriteFile(staging.path() / "summary.json", "new");
    staging.Commit();
  }
  EXPECT_EQ(testing::ReadFile(target / "summary.json"), "new");
}

TEST(StagedOutputDir, RefusesAnExistingFileAndLeavesItIntact) {
  const auto dir = testing::FreshDir("staging_file");
  const auto target = dir / "notes.txt";
  testing::WriteFile(target, "precious");
  const std::string error = ErrorOf([&] { StagedOutputDir staging(target, kRun, true); });
  EXPECT_NE(error.find("is an existing file"), std::string::npos) << error;
  EXPECT_EQ(testing::ReadFile(target), "precious");
}

// Shards start at the same moment on a cluster: each prepares the shared folder while the
// others do (a live Slurm array once failed a task on a marker being rewritten).
TEST(SharedOutputDir, ProcessesPreparingOneFolderTogetherAllSucceed) {
  const auto dir = testing::FreshDir("shared_race");
  const OutputKind sweep{"sweep", ""};
  int failures = 0;
  std::string first_error;
  for (int round = 0; round < 100; ++round) {
    const fs::path target = dir / std::to_string(round);
    std::vector<pid_t> children;
    for (int p = 0; p < 3; ++p) {
      const pid_t pid = ::fork();
      if (pid == 0) {
        try {
          PrepareSharedOutputDir(target, sweep);
          testing::WriteFile(target / fmt::format("shard{}", p), "x");
        } catch (const std::exception& e) {
          std::fprintf(stderr, "%s\n", e.what());
          ::_exit(1);
        }
        ::_exit(0);
      }
      children.push_back(pid);
    }
    for (const pid_t pid : children) {
      int status = 0;
      ::waitpid(pid, &status, 0);
      if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) ++failures;
    }
    EXPECT_EQ(testing::ReadFile(target / kResultMarker), "sweep\n");
  }
  EXPECT_EQ(failures, 0);
  // Only the folders themselves are left beside them (no marker temporaries).
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_TRUE(fs::is_directory(e.path())) << e.path();
  // A foreign folder is still refused.
  fs::create_directories(dir / "foreign");
  testing::WriteFile(dir / "foreign" / "notes.txt", "notes");
  EXPECT_NE(ErrorOf([&] {
              PrepareSharedOutputDir(dir / "foreign", sweep);
            }).find("vfgrasp did not write"),
            std::string::npos);
}

TEST(StagedOutputDir, RefusesAForeignFolderUnlessForced) {
  const auto dir = testing::FreshDir("staging_foreign");
  const auto target = dir / "mine";
  fs::create_directories(target / "sub");
  testing::WriteFile(target / "keep.txt", "keep");
  testing::WriteFile(target / "sub" / "notes.txt", "notes");
  const std::string error = ErrorOf([&] { StagedOutputDir staging(target, kRun); });
  EXPECT_NE(error.find("vfgrasp did not write"), std::string::npos) << error;
  EXPECT_NE(error.find("--force"), std::string::npos) << error;
  EXPECT_EQ(testing::ReadFile(target / "keep.txt"), "keep");
  EXPECT_EQ(testing::ReadFile(target / "sub" / "notes.txt"), "notes");
  // Another command's result is refused too.
  const auto render = dir / "render";
  {
    StagedOutputDir staging(render, {"render", "render.json"});
    staging.Commit();
  }
  EXPECT_NE(ErrorOf([&] { StagedOutputDir staging(render, kRun); }).find("vfgrasp render"),
            std::string::npos);
  // --force replaces the folder.
  {
    StagedOutputDir staging(target, kRun, true);
    staging.Commit();
  }
  EXPECT_FALSE(fs::exists(target / "keep.txt"));
  EXPECT_TRUE(fs::exists(target / kResultMarker));
}

TEST(StagedOutputDir, ReplacesAResultWrittenBeforeTheMarkerExisted) {
  const auto dir = testing::FreshDir("staging_legacy");
  const auto target = dir / "old_run";
  fs::create_directories(target);
  testing::WriteFile(target / "manifest.json", "{}");
  StagedOutputDir staging(target, kRun);
  staging.Commit();
  EXPECT_FALSE(fs::exists(target / "manifest.json"));
}

TEST(StagedOutputDir, NormalisesTrailingSlashAndRefusesEmptyPaths) {
  const auto dir = testing::FreshDir("staging_slash");
  EXPECT_EQ(NormalizeOutputPath(dir / "x" / ""), dir / "x");
  EXPECT_NE(ErrorOf([] { NormalizeOutputPath(""); }).find("--out is empty"), std::string::npos);
  EXPECT_NE(ErrorOf([] { NormalizeOutputPath("/"); }).find("does not name a folder"),
            std::string::npos);
  {
    StagedOutputDir staging(dir.string() + "/x/", kRun);
    staging.Commit();
  }
  EXPECT_TRUE(fs::is_directory(dir / "x"));
}

TEST(StagedOutputDir, RemovesStagingFoldersOfDeadProcessesOnly) {
  const auto dir = testing::FreshDir("staging_stale");
  const auto target = dir / "result";
  // A staging folder of this (live) process, and one of a pid that no longer exists.
  StagedOutputDir live(target, kRun);
  const std::string name = live.path().filename().string();
  const std::string dead_name = name.substr(0, name.rfind('-') + 1) + "999999999";
  fs::create_directories(dir / dead_name);
  testing::WriteFile(dir / dead_name / "trace.csv", "partial");
  EXPECT_EQ(RemoveStaleStaging(target), 1);
  EXPECT_FALSE(fs::exists(dir / dead_name));
  EXPECT_TRUE(fs::exists(live.path()));
}

// Part "Paths and messages" of issue 24: long names, symbolic links.

// Removes a test's folder unless the test failed (then it says where it is).
void CleanUp(const fs::path& dir) {
  if (::testing::Test::HasFailure()) {
    std::printf("kept %s\n", dir.c_str());
    return;
  }
  fs::remove_all(dir);
}

TEST(StagedOutputDir, ALegalLongNameFitsItsSideFoldersAndTheirCleanUp) {
  const auto dir = testing::FreshDir("staging_long");
  for (const std::size_t length : {std::size_t{200}, std::size_t{250}, std::size_t{NAME_MAX}}) {
    // ASCII, and UTF-8 whose characters must not be cut in half.
    for (const std::string_view unit : {std::string_view("n"), std::string_view("\xc3\xa9")}) {
      std::string name;
      while (name.size() + unit.size() <= length) name.append(unit);
      const fs::path target = dir / name;
      {
        StagedOutputDir staging(target, kRun);
        EXPECT_LE(staging.path().filename().string().size(), std::size_t{NAME_MAX});
        testing::WriteFile(staging.path() / "summary.json", "first");
        // A dead process's staging folder beside it is found by the same short name.
        const std::string own = staging.path().filename().string();
        const std::string dead = own.substr(0, own.rfind('-') + 1) + "999999999";
        fs::create_directories(dir / dead);
        EXPECT_EQ(RemoveStaleStaging(target), 1) << name.size();
        EXPECT_FALSE(fs::exists(dir / dead));
        staging.Commit();
      }
      {
        StagedOutputDir staging(target, kRun);  // replaces it through the ".old" side folder
        testing::WriteFile(staging.path() / "summary.json", "second");
        staging.Commit();
      }
      EXPECT_EQ(testing::ReadFile(target / "summary.json"), "second");
      PrepareSharedOutputDir(dir / "shared" / name, {"sweep", ""});
    }
  }
  int entries = 0;  // the folders, nothing beside them
  for (const fs::path& folder : {dir, dir / "shared"})
    for (const auto& e : fs::directory_iterator(folder)) {
      EXPECT_NE(e.path().filename().string()[0], '.') << e.path();
      ++entries;
    }
  EXPECT_EQ(entries, 13);  // 6 results, "shared" and the 6 shared folders in it
  CleanUp(dir);
}

TEST(StagedOutputDir, FollowsALinkToAFolderAndRefusesOtherLinks) {
  const auto dir = testing::FreshDir("staging_links");
  // A link to a folder: the results go into the folder, the link stays a link.
  fs::create_directories(dir / "real");
  fs::create_directory_symlink("real", dir / "link");
  {
    StagedOutputDir staging(dir / "link", kRun);
    EXPECT_EQ(staging.target(), dir / "real");
    testing::WriteFile(staging.path() / "summary.json", "via link");
    staging.Commit();
  }
  EXPECT_TRUE(fs::is_symlink(dir / "link"));
  EXPECT_EQ(testing::ReadFile(dir / "real" / "summary.json"), "via link");
  {
    StagedOutputDir again(dir / "link", kRun);  // a previous result, through the link
    again.Commit();
  }
  EXPECT_TRUE(fs::is_symlink(dir / "link"));
  // A link to a folder vfgrasp did not write is refused like the folder.
  fs::create_directories(dir / "mine");
  testing::WriteFile(dir / "mine" / "keep.txt", "keep");
  fs::create_directory_symlink(dir / "mine", dir / "to_mine");
  EXPECT_NE(ErrorOf([&] { StagedOutputDir s(dir / "to_mine", kRun); }).find("did not write"),
            std::string::npos);
  // Links that lead nowhere, to a file, or round in a loop.
  testing::WriteFile(dir / "file.txt", "precious");
  fs::create_symlink("file.txt", dir / "to_file");
  fs::create_symlink("nothing", dir / "dangling");
  fs::create_symlink("loop", dir / "loop");
  const struct {
    std::string out, expect;
  } cases[] = {{"to_file", "is a symbolic link to 'file.txt', which is not a folder"},
               {"dangling", "is a symbolic link to 'nothing', which does not exist"},
               {"loop", "is a symbolic link that leads round in a loop"},
               {"loop/x", "symbolic link on the way leads round in a loop"},
               {"file.txt/x", "Not a directory"}};
  for (const auto& c : cases) {
    const std::string error = ErrorOf([&] { StagedOutputDir s(dir / c.out, kRun, true); });
    EXPECT_NE(error.find(c.expect), std::string::npos) << c.out << ": " << error;
    EXPECT_NE(error.find("--out '" + (dir / c.out).string() + "'"), std::string::npos) << error;
  }
  EXPECT_EQ(testing::ReadFile(dir / "file.txt"), "precious");
  EXPECT_EQ(testing::ReadFile(dir / "mine" / "keep.txt"), "keep");
  CleanUp(dir);
}

}  // namespace
}  // namespace vfg::run
