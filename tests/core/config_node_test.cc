#include "core/config_node.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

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
  const auto file = std::filesystem::temp_directory_path() / "vfg_override.yaml";
  { std::ofstream(file) << "a: 1\nsub:\n  k: 2\n"; }
  const ConfigNode n =
      ConfigNode::LoadFile(file, {"sub.k=5", "a=[1, 2]", "new.deep.key=true"});
  EXPECT_EQ(n.Child("sub").Get<int>("k"), 5);
  EXPECT_EQ(n.Get<std::vector<double>>("a"), (std::vector<double>{1, 2}));
  EXPECT_TRUE(n.Child("new").Child("deep").Get<bool>("key"));
  EXPECT_THROW(ConfigNode::LoadFile(file, {"novalue"}), ConfigError);
  EXPECT_THROW(ConfigNode::LoadFile(file, {"a.b=1"}), ConfigError);  // a is not a mapping
}

}  // namespace
}  // namespace vfg
