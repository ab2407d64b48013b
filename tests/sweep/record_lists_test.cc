// A new summary field, added as src/cosim/README.md ("Adding a summary field") says: its member
// and one line in EpisodeSummary::Fields give summary.json's key and ReadSummary's check; one
// line in EpisodeResult::Fields gives results.csv's column. The test-only structs below add one
// field that way and see it written, read back and in the CSV header and row.

#include <gtest/gtest.h>

#include <string>

#include "core/error.h"
#include "core/record_fields.h"
#include "cosim/summary_json.h"
#include "sweep/sweep_results.h"

namespace vfg::sweep {
namespace {

// The summary with one more field: the member and its line.
struct SummaryWithGripMargin : cosim::EpisodeSummary {
  double grip_margin_N = 0.0;

  template <class Self, class V>
  static void Fields(Self& s, V& v) {
    cosim::EpisodeSummary::Fields(s, v);
    v("grip_margin_N", s.grip_margin_N);
  }
};

// results.csv's row over that summary (its `summary` hides EpisodeResult's, so the row's list
// reads the longer one) with the field as a column: one more line.
struct RowWithGripMargin : EpisodeResult {
  SummaryWithGripMargin summary;

  template <class Self, class V>
  static void Fields(Self& r, V& v) {
    EpisodeResult::Fields(r, v);
    v("grip_margin_N", r.summary.grip_margin_N);
  }
};

TEST(RecordLists, ASummaryFieldAddedToTheListIsWrittenReadBackAndAColumn) {
  SummaryWithGripMargin s;
  s.switch_count = 2;
  s.grip_margin_N = 0.375;
  const nlohmann::json written = RecordToJson(s);
  EXPECT_EQ(written.at("grip_margin_N"), 0.375);
  // Everything else is summary.json as it is.
  nlohmann::json rest = written;
  rest.erase("grip_margin_N");
  EXPECT_EQ(rest, cosim::SummaryToJson(s));

  SummaryWithGripMargin read;
  RecordFromJson(written, "run/summary.json", read);
  EXPECT_EQ(read.grip_margin_N, 0.375);
  EXPECT_EQ(read.switch_count, 2);
  // A summary.json without it is refused, the key named.
  try {
    RecordFromJson(rest, "run/summary.json", read);
    ADD_FAILURE() << "a summary without grip_margin_N was read";
  } catch (const vfg::Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "run/summary.json: key 'grip_margin_N' is missing (written by another vfgrasp "
              "version?)");
  }

  RowWithGripMargin row;
  row.spec.id = "a";
  row.spec.parameters = {{"noise", "0.5"}};
  row.summary = read;
  const std::string header = RecordCsvHeader<EpisodeResult>({"noise"});  // ends "\n"
  EXPECT_EQ(RecordCsvHeader<RowWithGripMargin>({"noise"}),
            header.substr(0, header.size() - 1) + ",grip_margin_N\n");
  const std::string line = RecordCsvRow(row, {"noise"});
  EXPECT_EQ(line.substr(0, 14), "0,a,,0.5,ok,1,");
  EXPECT_EQ(line.substr(line.size() - 7), ",0.375\n");
}

}  // namespace
}  // namespace vfg::sweep
