#include "core/config_node.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/time.h"
#include "support/temp_dirs.h"

namespace vfg {
namespace {

TEST(ConfigNode, ReadsTypedValuesAndDefaults) {
  const ConfigNode n = ConfigNode::LoadString(
      "a: 1.5\nb: 3\nc: true\nd: hello\ne: [1, 2, 3]\nm: [[1,0,0],[0,1,0],[0,0,1]]\n", "t.yaml");
  EXPECT_DOUBLE_EQ(n.Get<double>("a"), 1.5);
  EXPECT_EQ(n.Get<int>("b"), 3);
  EXPECT_TRUE(n.Get<bool>("c"));
  EXPECT_EQ(n.Get<std::string>("d"), "hello");
  EXPECT_EQ(n.Get<Eigen::Vector3d>("e"), Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(n.Get<Eigen::Matrix3d>("m"), Eigen::Matrix3d::Identity());
  EXPECT_DOUBLE_EQ(n.Get<double>("missing", 7.0), 7.0);
  EXPECT_NO_THROW(n.Finish());
}

TEST(ConfigNode, WrongTypeNamesLineAndKey) {
  const ConfigNode n = ConfigNode::LoadString("x: 1\nsub:\n  k: abc\n", "t.yaml");
  try {
    n.Child("sub").Get<double>("k");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.line(), 3);
    EXPECT_EQ(e.key(), "sub.k");
    EXPECT_EQ(std::string(e.what()), "t.yaml:3: key 'sub.k': expected a number, got 'abc'");
  }
}

TEST(ConfigNode, UnknownAndMissingKeysAreErrors) {
  const ConfigNode n = ConfigNode::LoadString("known: 1\ntypo: 2\n", "t.yaml");
  n.Get<int>("known");
  EXPECT_THROW(n.Finish(), ConfigError);
  EXPECT_THROW(n.Get<int>("absent"), ConfigError);
}

TEST(ConfigNode, RejectsNonFiniteAndBadYaml) {
  EXPECT_THROW(ConfigNode::LoadString("a: .nan\n", "t.yaml").Get<double>("a"), ConfigError);
  EXPECT_THROW(ConfigNode::LoadString("a: [1, 2\n", "t.yaml"), ConfigError);
  EXPECT_THROW(ConfigNode::LoadString("- 1\n- 2\n", "t.yaml"), ConfigError);
  EXPECT_THROW(ConfigNode::LoadFile("/nonexistent/file.yaml"), ConfigError);
}

TEST(ConfigNode, ChildrenReportIndexedPaths) {
  const ConfigNode n = ConfigNode::LoadString("list:\n  - {a: 1}\n  - {a: x}\n", "t.yaml");
  const auto items = n.Children("list");
  ASSERT_EQ(items.size(), 2u);
  try {
    items[1].Get<double>("a");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "list[1].a");
  }
}

}  // namespace
}  // namespace vfg

namespace vfg {
namespace {

TEST(ConfigNode, OverridesReplaceAndAddNestedKeys) {
  const auto file = vfg::testing::TempPath("vfg_override.yaml");
  { std::ofstream(file) << "a: 1\nsub:\n  k: 2\n"; }
  const ConfigNode n = ConfigNode::LoadFile(file, {"sub.k=5", "a=[1, 2]", "new.deep.key=true"});
  EXPECT_EQ(n.Child("sub").Get<int>("k"), 5);
  EXPECT_EQ(n.Get<std::vector<double>>("a"), (std::vector<double>{1, 2}));
  EXPECT_TRUE(n.Child("new").Child("deep").Get<bool>("key"));
  EXPECT_THROW(ConfigNode::LoadFile(file, {"novalue"}), ConfigError);
  EXPECT_THROW(ConfigNode::LoadFile(file, {"a.b=1"}), ConfigError);  // a is not a mapping
}

}  // namespace
}  // namespace vfg

namespace vfg {
namespace {

// The message of the ConfigError `f` throws ("" if none).
template <typename F>
std::string ConfigErrorOf(F&& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ConfigNode, DuplicateKeysNameBothLines) {
  const std::string e = ConfigErrorOf(
      [] { ConfigNode::LoadString("a: 1\nsub:\n  k: 1\n  j: 2\n  k: 3\n", "t.yaml"); });
  EXPECT_EQ(e, "t.yaml:5: key 'sub.k': given twice, on line 3 and on line 5 (keep one)");
}

TEST(ConfigNode, NonScalarKeysAndDeepNestingAreClearErrors) {
  EXPECT_EQ(ConfigErrorOf([] { ConfigNode::LoadString("? [1, 2]\n: 3\n", "t.yaml"); }),
            "t.yaml:1: a mapping key must be a plain name, not a list or a mapping");
  const std::string deep = "a: " + std::string(3000, '[') + std::string(3000, ']') + "\n";
  EXPECT_NE(
      ConfigErrorOf([&] { ConfigNode::LoadString(deep, "t.yaml"); }).find("nested too deeply"),
      std::string::npos);
  const std::string nested = "a: " + std::string(70, '[') + std::string(70, ']') + "\n";
  EXPECT_NE(ConfigErrorOf([&] {
              ConfigNode::LoadString(nested, "t.yaml");
            }).find("nested deeper than 64 levels"),
            std::string::npos);
}

TEST(ConfigNode, NullValuesAreNeitherAValueNorTheDefault) {
  const ConfigNode n = ConfigNode::LoadString("dt_s: ~\nempty:\n", "t.yaml");
  EXPECT_EQ(ConfigErrorOf([&] { n.Get<double>("dt_s", 1.0); }),
            "t.yaml:1: key 'dt_s': has no value (null or empty); give a value, or delete the key "
            "to use the default");
  EXPECT_NE(ConfigErrorOf([&] { n.Get<double>("empty"); }).find("has no value"), std::string::npos);
}

TEST(ConfigNode, TimeFieldsAreRangeCheckedBeforeConversion) {
  const ConfigNode n = ConfigNode::LoadString("a_s: 1.0e300\nb_s: -1\nc_s: 2.5\n", "t.yaml");
  EXPECT_EQ(ConfigErrorOf([&] { n.GetSeconds("a_s"); }),
            "t.yaml:1: key 'a_s': 1e+300 s is outside [0, 1e+06] s");
  EXPECT_NE(ConfigErrorOf([&] { n.GetSeconds("b_s", 0.0, 0.0); }).find("outside"),
            std::string::npos);
  EXPECT_DOUBLE_EQ(n.GetSeconds("c_s"), 2.5);
  // The conversion itself refuses what integer microseconds cannot hold.
  EXPECT_THROW(SecondsToUs(1e300), std::out_of_range);
  EXPECT_THROW(SecondsToUs(std::nan("")), std::out_of_range);
  EXPECT_EQ(SecondsToUs(1.5), 1500000);
}

TEST(ConfigNode, FilesMustBeRegularAndOfASaneSize) {
  const auto dir = vfg::testing::TempPath("vfg_config_files");
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir / "sub");
  EXPECT_NE(ConfigErrorOf([&] { ConfigNode::LoadFile(dir / "sub"); }).find("is a directory"),
            std::string::npos);
  EXPECT_NE(ConfigErrorOf([] { ConfigNode::LoadFile("/dev/zero"); }).find("not a regular file"),
            std::string::npos);
  { std::ofstream(dir / "big.yaml") << std::string(kMaxConfigFileBytes + 1, '#'); }
  EXPECT_NE(ConfigErrorOf([&] { ConfigNode::LoadFile(dir / "big.yaml"); }).find("larger than"),
            std::string::npos);
  { std::ofstream(dir / "main.yaml") << "model: sub\n"; }
  const ConfigNode n = ConfigNode::LoadFile(dir / "main.yaml");
  const std::string e = ConfigErrorOf([&] { n.GetExistingFile("model"); });
  EXPECT_NE(e.find("main.yaml:1: key 'model':"), std::string::npos) << e;
  EXPECT_NE(e.find("is a directory"), std::string::npos) << e;
}

TEST(ConfigNode, ErrorsAboutOverriddenKeysNameTheOverride) {
  const auto file = vfg::testing::TempPath("vfg_override_origin.yaml");
  { std::ofstream(file) << "a: 1\noutput: {video: true}\n"; }
  const ConfigNode n = ConfigNode::LoadFile(
      file, std::vector<ConfigOverride>{{"output.vidoe=false", "dataset.yaml:7"}});
  n.Get<int>("a");
  const ConfigNode output = n.Child("output");
  output.Get<bool>("video");
  const std::string e = ConfigErrorOf([&] { output.Finish(); });
  EXPECT_NE(e.find("key 'output.vidoe' (set by override 'output.vidoe=false' from "
                   "dataset.yaml:7): unknown key"),
            std::string::npos)
      << e;
  EXPECT_NE(ConfigErrorOf([&] { ConfigNode::LoadFile(file, {"a="}); }).find("has no value"),
            std::string::npos);
}

}  // namespace
}  // namespace vfg

// Part "Paths and messages" of issue 24: overrides of list items ("cameras[1].role=record").
namespace vfg {
namespace {

TEST(ConfigNode, OverridesChangeListItemsByIndex) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("vfg_override_items_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto file = dir / "rig.yaml";
  {
    std::ofstream(file) << "cameras:\n  - {name: a, role: estimate}\n  - name: b\n    role: "
                           "estimate\n    mount: {link: base}\nm: [[1, 2], [3, 4]]\none: {k: 1}\n";
  }
  const ConfigNode n =
      ConfigNode::LoadFile(file, {"cameras[1].role=record", "cameras[1].mount.link=palm",
                                  "m[1][0]=9", "cameras[0]={name: z}"});
  const std::vector<ConfigNode> cameras = n.Children("cameras");
  ASSERT_EQ(cameras.size(), 2u);
  EXPECT_EQ(cameras[0].Get<std::string>("name"), "z");
  EXPECT_FALSE(cameras[0].Has("role"));
  EXPECT_EQ(cameras[1].Get<std::string>("name"), "b");
  EXPECT_EQ(cameras[1].Get<std::string>("role"), "record");
  EXPECT_EQ(cameras[1].Child("mount").Get<std::string>("link"), "palm");
  EXPECT_EQ(ConfigNode::ToFlowYaml(n.GetRaw("m")), "[[1, 2], [9, 4]]");
  // An error about an overridden item names the override.
  const std::string bad = ConfigErrorOf([&] {
    ConfigNode::LoadFile(file, {"cameras[1].role=watch"}).Children("cameras")[1].Fail("role", "x");
  });
  EXPECT_NE(bad.find("key 'cameras[1].role' (set by override 'cameras[1].role=watch'"),
            std::string::npos)
      << bad;
  // Items that do not exist, names that are no lists, malformed indices.
  const struct {
    std::string assignment, expect;
  } refused[] = {
      {"cameras[2].role=record", "'cameras' has 2 items (from 0): 'cameras[2]' does not exist"},
      {"one[0].k=2", "'one' is not a list here"},
      {"missing[0]=2", "'missing' is not a list here"},
      {"m[0][5]=1", "'m[0]' has 2 items"},
      {"m[0][0].x=1", "'m[0][0]' is not a mapping"},
      {"cameras[x].role=1", "'cameras[x]' is not NAME or NAME[INDEX]"},
      {"cameras[].role=1", "is not NAME or NAME[INDEX]"},
      {"cameras[1.role=1", "is not NAME or NAME[INDEX]"},
      {"cameras[-1].role=1", "is not NAME or NAME[INDEX]"},
      {"cameras[99999999999].role=1", "is not NAME or NAME[INDEX]"},
      {"[0].role=1", "has an empty key"},
  };
  for (const auto& r : refused) {
    const std::string e = ConfigErrorOf([&] { ConfigNode::LoadFile(file, {r.assignment}); });
    EXPECT_NE(e.find(r.expect), std::string::npos) << r.assignment << ": " << e;
    EXPECT_NE(e.find("(set by override '" + r.assignment + "'"), std::string::npos) << e;
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace vfg
