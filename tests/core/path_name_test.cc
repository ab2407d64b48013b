// The one rule for names that become file or folder names, and the strict --shard i/N.

#include "core/path_name.h"

#include <gtest/gtest.h>

#include <string>

#include "core/error.h"
#include "core/shard.h"

namespace vfg {
namespace {

TEST(PathName, OrdinaryNamesPass) {
  for (const char* name : {"fig4", "occlusion_sweep", "my sweep", "a.b", "x-1", "ünïcode", "a..b"})
    EXPECT_EQ(PathNameProblem(name), "") << name;
  EXPECT_EQ(PathNameProblem(std::string(kMaxPathNameBytes, 'a')), "");
}

TEST(PathName, NamesThatWouldLeaveTheFolderOrAddALineAreRefusedWithTheReason) {
  const struct {
    std::string name, reason;
  } refused[] = {
      {"", "must not be empty"},
      {".", "'.' is the current folder"},
      {"..", "'..' is the parent folder"},
      {"../keep/precious", "holds '/' or '\\'"},
      {"a/b", "holds '/' or '\\'"},
      {"/etc", "holds '/' or '\\'"},
      {"a\\b", "holds '/' or '\\'"},
      {"x\nexec touch PWNED_name #", "'x\\nexec touch PWNED_name #' holds a control character"},
      {"a\rb", "'a\\rb' holds a control character"},
      {"a\tb", "control character"},
      {std::string("a\0b", 3), "'a\\x00b' holds a control character"},
      {"a\x7f", "control character"},
      {".hidden", "starts with '.'"},
      {"-rf", "starts with '-'"},
      {std::string(kMaxPathNameBytes + 1, 'a'), "is 201 bytes long"},
  };
  for (const auto& r : refused) {
    const std::string problem = PathNameProblem(r.name);
    EXPECT_NE(problem.find(r.reason), std::string::npos) << Printable(r.name) << ": " << problem;
    EXPECT_FALSE(HasControlCharacter(problem)) << problem;  // messages stay one line
  }
  // A long name is quoted cut.
  EXPECT_LT(PathNameProblem(std::string(5000, 'a') + "/").size(), 200u);
}

TEST(Shard, OnlyTwoWholeNumbersWithIndexBelowCountAreAShard) {
  const Shard s = ParseShard("1/4");
  EXPECT_EQ(s.index, 1);
  EXPECT_EQ(s.count, 4);
  EXPECT_EQ(ParseShard("0/1").count, 1);
  EXPECT_EQ(ParseShard("007/010").Text(), "7/10");
  const struct {
    std::string text, reason;
  } refused[] = {
      {"", "expected i/N"},           {"0/ 2", "expected i/N"},  {"+1/2", "expected i/N"},
      {"1 /4", "expected i/N"},       {" 0/2", "expected i/N"},  {"0/2 ", "expected i/N"},
      {"-1/2", "expected i/N"},       {"0x1/2", "expected i/N"}, {"1/2/3", "expected i/N"},
      {"1", "expected i/N"},          {"0/2\n", "'0/2\\n'"},     {"1/0", "N must be at least 1"},
      {"2/2", "i must be less"},      {"3/2", "i must be less"}, {"99999999999/1", "too large"},
      {"0/99999999999", "too large"},
  };
  for (const auto& r : refused) {
    try {
      ParseShard(r.text);
      ADD_FAILURE() << "'" << Printable(r.text) << "' accepted";
    } catch (const Error& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind("--shard '", 0), 0u) << what;
      EXPECT_NE(what.find(r.reason), std::string::npos) << what;
    }
  }
}

}  // namespace
}  // namespace vfg
