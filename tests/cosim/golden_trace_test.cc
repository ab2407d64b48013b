// Golden traces: 2 s of fig4 (camera, AprilTag, the paper's controller with the fallback) and of
// paper_ground_truth (oracle) at 20 rows/s must match tests/cosim/golden/*.csv. A change of
// behaviour fails here; a refactor that changes nothing passes byte for byte. On another CPU the
// last digits may differ: values within 1e-7 (relative) pass with a note, anything more fails.
// VFGRASP_UPDATE_GOLDEN=1 rewrites the files (say why in the commit).

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "cosim/episode.h"
#include "support/episode_fixture.h"

namespace vfg::cosim {
namespace {

using testing::TraceTo;

namespace fs = std::filesystem;

std::string Read(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::vector<std::string>> Cells(const std::string& csv) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream lines(csv);
  for (std::string line; std::getline(lines, line);) {
    rows.emplace_back();
    std::istringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) rows.back().push_back(cell);
  }
  return rows;
}

// "" when the traces agree to `tolerance` (relative), else the first difference.
std::string Difference(const std::string& want, const std::string& got, double tolerance) {
  const auto a = Cells(want), b = Cells(got);
  if (a.size() != b.size()) return fmt::format("{} rows instead of {}", b.size(), a.size());
  for (std::size_t r = 0; r < a.size(); ++r) {
    if (a[r].size() != b[r].size()) return fmt::format("row {}: other column count", r);
    for (std::size_t c = 0; c < a[r].size(); ++c) {
      if (a[r][c] == b[r][c]) continue;
      if (r == 0) return fmt::format("column {} is '{}' instead of '{}'", c, b[r][c], a[r][c]);
      const double x = std::stod(a[r][c]), y = std::stod(b[r][c]);
      if (std::abs(x - y) > tolerance * std::max({1e-3, std::abs(x), std::abs(y)}))
        return fmt::format("row {}, column {}: {} instead of {}", r, a[0][c], b[r][c], a[r][c]);
    }
  }
  return "";
}

void ExpectGolden(const std::string& scenario_file, const std::string& golden_name) {
  Scenario sc = LoadScenario(testing::SourceRoot() / "experiments" / scenario_file,
                             std::vector<std::string>{"duration_s=2", "output.trace_rate_hz=20"});
  Trace trace(Episode::TraceColumns(Scenario{}));
  const EpisodeSummary s = Episode(sc).Run(TraceTo(&trace));
  ASSERT_EQ(s.status, RunStatus::kOk) << s.status_detail;
  const fs::path got_file = vfg::testing::TempPath("vfgrasp_" + golden_name);
  trace.WriteCsv(got_file);
  const std::string got = Read(got_file);
  const fs::path golden = testing::SourceRoot() / "tests" / "cosim" / "golden" / golden_name;
  if (std::getenv("VFGRASP_UPDATE_GOLDEN")) {
    std::ofstream(golden) << got;
    GTEST_SKIP() << "rewrote " << golden;
  }
  const std::string want = Read(golden);
  ASSERT_FALSE(want.empty()) << golden << " is missing";
  if (got == want) return;
  const std::string difference = Difference(want, got, 1e-7);
  EXPECT_EQ(difference, "") << golden << " differs beyond float noise (behaviour changed?); "
                            << "this run's trace: " << got_file;
  if (difference.empty())
    std::cout << "note: " << golden_name << " agrees to 1e-7 but not byte for byte (another CPU?)"
              << std::endl;
}

TEST(GoldenTrace, Fig4FirstTwoSeconds) { ExpectGolden("fig4.yaml", "fig4_2s.csv"); }

TEST(GoldenTrace, PaperGroundTruthFirstTwoSeconds) {
  ExpectGolden("paper_ground_truth.yaml", "paper_ground_truth_2s.csv");
}

}  // namespace
}  // namespace vfg::cosim
