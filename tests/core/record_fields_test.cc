// One field list per output record drives its JSON (written and read back) and its CSV header
// and rows; adding a field is one line in that list.

#include "core/record_fields.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace vfg {
namespace {

enum class Verdict { kPass, kFail };
inline constexpr EnumTable<Verdict, 2> kVerdictNames = {
    {{Verdict::kPass, "pass"}, {Verdict::kFail, "fail"}}};
constexpr const auto& NamesOf(Verdict) { return kVerdictNames; }

// A record as a product's would be; `extra` is the field a developer adds: the member and its
// one line in the list below, nothing else.
struct Row {
  std::string name = "a,b";
  Verdict verdict = Verdict::kPass;
  bool kept = true;
  double error_m = 0.25;
  std::int64_t frames = 12;
  std::vector<std::pair<std::string, std::string>> parameters = {{"gain", "2"}};
  double wall_s = 1.0;
  double extra = 7.5;  // the new field

  template <class Self, class V>
  static void Fields(Self& s, V& v) {
    v("name", s.name, Essential());
    v("verdict", s.verdict, Essential());
    v("kept", s.kept);
    v("error_m", s.error_m);
    v("frames", s.frames);
    v.Columns(s.parameters);
    v("wall_s", s.wall_s, CsvNumber("{:.2f}"));
    v("extra", s.extra);  // the one line that adds the field everywhere
  }
};

TEST(RecordFields, ANewFieldIsOneLineInJsonCsvHeaderAndRow) {
  Row r;
  const nlohmann::json j = RecordToJson(r);
  EXPECT_EQ(j["extra"], 7.5);
  EXPECT_EQ(RecordCsvHeader<Row>({"gain", "mass"}),
            "name,verdict,kept,error_m,frames,gain,mass,wall_s,extra\n");
  EXPECT_EQ(RecordCsvRow(r, {"gain", "mass"}), "\"a,b\",pass,1,0.25,12,2,,1.00,7.5\n");
  Row back;
  back.extra = 0.0;
  RecordFromJson(j, "row.json", back);
  EXPECT_EQ(back.extra, 7.5);
}

TEST(RecordFields, JsonRoundTripsAndTheEssentialPartStandsAlone) {
  Row r;
  r.name = "b";
  r.verdict = Verdict::kFail;
  r.kept = false;
  r.error_m = std::numeric_limits<double>::quiet_NaN();
  r.frames = 3;
  const nlohmann::json j = RecordToJson(r);
  EXPECT_TRUE(j["error_m"].is_null());
  EXPECT_FALSE(j.contains("parameters"));  // Columns are CSV only
  Row back;
  RecordFromJson(j, "row.json", back);
  EXPECT_EQ(RecordToJson(back), j);
  EXPECT_TRUE(std::isnan(back.error_m));
  EXPECT_EQ(RecordCsvRow(r), "b,fail,0,,3,1.00,7.5\n");  // not finite: an empty cell
  const nlohmann::json essential = RecordToJson(r, RecordPart::kEssential);
  EXPECT_EQ(essential, nlohmann::json({{"name", "b"}, {"verdict", "fail"}}));
  Row short_back;
  RecordFromJson(essential, "row.json", short_back, RecordPart::kEssential);
  EXPECT_EQ(short_back.verdict, Verdict::kFail);
}

TEST(RecordFields, ReadingIsStrictAndNamesFileAndKey) {
  nlohmann::json j = RecordToJson(Row{});
  j.erase("frames");
  Row r;
  try {
    RecordFromJson(j, "row.json", r);
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(),
                 "row.json: key 'frames' is missing (written by another vfgrasp version?)");
  }
  j = RecordToJson(Row{});
  j["kept"] = 1;
  try {
    RecordFromJson(j, "row.json", r);
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "row.json: key 'kept' must be true or false, got 1");
  }
  EXPECT_THROW(RecordFromJson(nlohmann::json::array(), "row.json", r), Error);
}

}  // namespace
}  // namespace vfg
