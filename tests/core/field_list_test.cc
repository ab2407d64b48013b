// One field list drives reading (FILE:LINE errors, unknown keys), validation of structs built in
// code, and the JSON echo.

#include "core/field_list.h"

#include <gtest/gtest.h>

#include "core/field_json.h"

namespace vfg {
namespace {

enum class Shape { kBox, kBall };
inline constexpr EnumTable<Shape, 2> kShapeNames = {{{Shape::kBox, "box"}, {Shape::kBall, "ball"}}};
constexpr const auto& NamesOf(Shape) { return kShapeNames; }

struct Inner {
  double gain = 1.0;
  template <class Self, class V>
  static void Fields(Self& s, V& v) {
    v("gain", s.gain, AtLeast(0));
  }
};

struct Example {
  std::string name;
  double rate_hz = 10.0;
  int count = 3;
  Shape shape = Shape::kBox;
  std::int64_t wait_us = 0;
  Inner inner;
  template <class Self, class V>
  static void Fields(Self& s, V& v) {
    v("name", s.name, NoRule().Required());
    v("rate_hz", s.rate_hz, AboveUpTo(0, 1e5, "Hz"));
    v("count", s.count, Between(1, 1000));
    v("shape", s.shape);
    v.Microseconds("wait_s", s.wait_us, AtLeast(0, "s"));
    v.Section("inner", s.inner);
  }
  void Check(FieldChecker& c) const {
    c.Require(count < rate_hz, "count", "must be below rate_hz");
  }
};

std::string ReadError(const std::string& yaml) {
  try {
    Example e;
    ReadFields(ConfigNode::LoadString(yaml, "x.yaml"), e);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(FieldList, ReadsListedFieldsOverDefaults) {
  Example e;
  ReadFields(ConfigNode::LoadString("name: a\nshape: ball\nwait_s: 0.25\ninner: {gain: 2}\n", "x"),
             e);
  EXPECT_EQ(e.name, "a");
  EXPECT_EQ(e.shape, Shape::kBall);
  EXPECT_EQ(e.wait_us, 250000);
  EXPECT_EQ(e.inner.gain, 2.0);
  EXPECT_EQ(e.rate_hz, 10.0);
}

TEST(FieldList, ReadErrorsNameTheLineKeyAndRule) {
  EXPECT_EQ(ReadError("name: a\nrate_hz: 0\n"), "x.yaml:2: key 'rate_hz': must be in (0, 1e5] Hz");
  EXPECT_EQ(ReadError("name: a\ncount: 0\n"), "x.yaml:2: key 'count': must be in [1, 1000]");
  EXPECT_NE(ReadError("name: a\nshape: cone\n").find("must be one of box | ball, got 'cone'"),
            std::string::npos);
  EXPECT_NE(ReadError("name: a\nrate: 1\n").find("unknown key"), std::string::npos);
  EXPECT_NE(ReadError("rate_hz: 1\n").find("key 'name'"), std::string::npos);
  EXPECT_EQ(ReadError("name: a\ninner: {gain: -1}\n"), "x.yaml:2: key 'inner.gain': must be >= 0");
  EXPECT_EQ(ReadError("name: a\ncount: 20\n"), "x.yaml:2: key 'count': must be below rate_hz");
}

TEST(FieldList, ValidatesStructsBuiltInCode) {
  Example e;
  e.name = "a";
  EXPECT_NO_THROW(ValidateFields(e, "example"));
  e.inner.gain = -2;
  try {
    ValidateFields(e, "example");
    FAIL();
  } catch (const Error& error) {
    EXPECT_STREQ(error.what(), "example.inner.gain = -2: must be >= 0");
  }
  e.inner.gain = 1;
  e.rate_hz = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(ValidateFields(e, "example"), Error);
  e.rate_hz = 10;
  e.shape = static_cast<Shape>(7);
  EXPECT_THROW(ValidateFields(e, "example"), Error);
}

TEST(FieldList, EchoesEveryFieldAsJson) {
  Example e;
  e.name = "a";
  e.wait_us = 1500;
  const nlohmann::json j = FieldsToJson(e);
  EXPECT_EQ(j["name"], "a");
  EXPECT_EQ(j["shape"], "box");
  EXPECT_DOUBLE_EQ(j["wait_s"].get<double>(), 0.0015);
  EXPECT_EQ(j["inner"]["gain"], 1.0);
  EXPECT_EQ(j.size(), 6u);
}

// A vector read as two groups of entries (as the joint angles per joint group) and a matrix used
// as its nearest rotation.
struct Grouped {
  Eigen::VectorXd values = Eigen::VectorXd::Zero(5);
  GivenRotation turn;
  template <class Self, class V>
  static void Fields(Self& s, V& v) {
    auto head = SegmentOf(s.values, 0, 2), tail = SegmentOf(s.values, 2, 3);
    v("head", head, AtLeast(0));
    v("tail", tail, Finite());
    v("turn", s.turn);
  }
};

std::string GroupedError(const std::string& yaml) {
  try {
    Grouped g;
    ReadFields(ConfigNode::LoadString(yaml, "g.yaml"), g);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(FieldList, SegmentsFillTheirPartOfAVectorAndARotationIsProjected) {
  Grouped g;
  ReadFields(ConfigNode::LoadString("head: [1, 2]\ntail: [3, 4, 5]\n"
                                    "turn: [[0, -1.01, 0], [1, 0, 0], [0, 0, 1]]\n",
                                    "g.yaml"),
             g);
  EXPECT_EQ(g.values, (Eigen::VectorXd(5) << 1, 2, 3, 4, 5).finished());
  EXPECT_TRUE(IsRotation(g.turn.rotation, 1e-12));
  EXPECT_NEAR(g.turn.residual, 0.01, 1e-12);
  const nlohmann::json j = FieldsToJson(g);
  EXPECT_EQ(j["head"], nlohmann::json({1.0, 2.0}));
  EXPECT_EQ(j["tail"], nlohmann::json({3.0, 4.0, 5.0}));
  EXPECT_EQ(j["turn_given"][0][1], -1.01);
  EXPECT_NEAR(j["turn"][0][1].get<double>(), -1.0, 1e-12);
  EXPECT_NEAR(j["turn_projection_residual"].get<double>(), 0.01, 1e-12);

  EXPECT_EQ(GroupedError("head: [1]\n"), "g.yaml:1: key 'head': needs 2 values, got 1");
  EXPECT_EQ(GroupedError("head: [1, -1]\n"), "g.yaml:1: key 'head': entries must be >= 0");
  EXPECT_NE(GroupedError("tail: [1, .inf, 2]\n").find("not a finite number"), std::string::npos);
  EXPECT_NE(GroupedError("turn: [[1, 0, 0], [0, 1, 0], [0, 0, 0.9]]\n").find("two decimals"),
            std::string::npos);
  g.values[3] = std::numeric_limits<double>::infinity();  // a list built in code
  EXPECT_THROW(ValidateFields(g, "g"), Error);
  g.values.resize(4);
  EXPECT_THROW(ValidateFields(g, "g"), Error);  // the tail needs entries 2..4
}

TEST(FieldRule, ReasonsReadAsPeopleWriteThem) {
  EXPECT_EQ(Above(0, "m").Reason(), "must be > 0 m");
  EXPECT_EQ(AtLeast(0).Reason(), "must be >= 0");
  EXPECT_EQ(Between(1e-6, 0.01, "s").Reason(), "must be in [1e-6, 0.01] s");
  EXPECT_EQ(AboveUpTo(0, 1000).Reason(), "must be in (0, 1000]");
  EXPECT_EQ(Above(0).Note("why").Reason(), "must be > 0 (why)");
  EXPECT_EQ(Finite().Reason(), "must be finite");
  EXPECT_FALSE(Finite().Admits(std::numeric_limits<double>::infinity()));
  EXPECT_FALSE(Above(0).Admits(0.0));
  EXPECT_FALSE(AtLeast(0).Admits(std::numeric_limits<double>::quiet_NaN()));
}

}  // namespace
}  // namespace vfg
