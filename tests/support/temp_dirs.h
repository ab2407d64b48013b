#pragma once
// Temporary folders of the tests: removed once the test that made them passes (folders made
// outside a test, e.g. in SetUpTestSuite, once the whole test program passes); a failing test
// keeps them and prints where, to look at or rerun by hand.

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <system_error>
#include <vector>

namespace vfg::testing {

class TempDirCleanup : public ::testing::EmptyTestEventListener {
 public:
  /// Removes `path` (a folder or a file) when the current test (or, outside a test, the program)
  /// ends having passed.
  static void Add(const std::filesystem::path& path) {
    TempDirCleanup& self = Get();
    (::testing::UnitTest::GetInstance()->current_test_info() ? self.test_ : self.program_)
        .push_back(path);
  }

  void OnTestEnd(const ::testing::TestInfo& info) override {
    Finish(&test_, info.result()->Passed(),
           std::string(info.test_suite_name()) + "." + info.name());
  }
  void OnTestProgramEnd(const ::testing::UnitTest& unit_test) override {
    Finish(&program_, unit_test.Passed(), "the test program");
  }

 private:
  // The one listener, appended to gtest's (which owns it) when the first path is added.
  static TempDirCleanup& Get() {
    static TempDirCleanup* const self = [] {
      auto* listener = new TempDirCleanup;
      ::testing::UnitTest::GetInstance()->listeners().Append(listener);
      return listener;
    }();
    return *self;
  }
  static void Finish(std::vector<std::filesystem::path>* paths, bool passed,
                     const std::string& who) {
    for (const std::filesystem::path& p : *paths) {
      std::error_code ec;
      if (passed)
        std::filesystem::remove_all(p, ec);
      else if (std::filesystem::exists(p, ec))
        std::printf("[   KEPT   ] %s failed: its files are in %s\n", who.c_str(), p.c_str());
    }
    paths->clear();
  }

  std::vector<std::filesystem::path> test_, program_;
};

/// `name` under the system temp folder, removed when the current test passes (TempDirCleanup).
inline std::filesystem::path TempPath(const std::string& name) {
  const std::filesystem::path path = std::filesystem::temp_directory_path() / name;
  TempDirCleanup::Add(path);
  return path;
}

}  // namespace vfg::testing
