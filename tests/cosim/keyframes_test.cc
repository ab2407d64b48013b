#include "cosim/keyframes.h"

#include <gtest/gtest.h>

#include "core/field_json.h"

namespace vfg::cosim {
namespace {

// A struct holding a path as the scenario's sections do.
struct Moving {
  KeyframePath<kPositionKey> path;
  template <class Self, class V>
  static void Fields(Self& s, V& v) {
    v.List("path", s.path.keys, true);
  }
  void Check(FieldChecker& c) const { CheckKeyframes(c, "path", path, true); }
};

TEST(KeyframePath, InterpolatesLinearlyAndHoldsOutside) {
  KeyframePath<kPositionKey> p;
  p.keys.resize(2);
  p.keys[0].t_s = 1.0;
  p.keys[1].t_s = 3.0;
  p.keys[1].value = Eigen::Vector3d(2, -2, 4);
  EXPECT_EQ(p.At(0.0), Eigen::Vector3d(0, 0, 0));
  EXPECT_EQ(p.At(2.0), Eigen::Vector3d(1, -1, 2));
  EXPECT_EQ(p.At(9.0), Eigen::Vector3d(2, -2, 4));
}

// The message of the ConfigError that reading `text` into a Moving throws ("" if none).
std::string ReadError(const std::string& text) {
  try {
    ReadFieldsOver(ConfigNode::LoadString(text, "k.yaml"), Moving{});
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(KeyframePath, RejectsNonIncreasingTimesAtTheEntry) {
  const std::string e =
      ReadError("path:\n  - {t: 1, position: [0, 0, 0]}\n  - {t: 1, position: [1, 0, 0]}\n");
  EXPECT_NE(e.find("k.yaml:3"), std::string::npos) << e;
  EXPECT_NE(e.find("path[1].t"), std::string::npos) << e;
  EXPECT_NE(e.find("must increase"), std::string::npos) << e;
  EXPECT_NE(ReadError("path: [{t: 1, positon: [0, 0, 0]}]\n"), "");
  EXPECT_NE(ReadError("path: [{t: -1, position: [0, 0, 0]}]\n"), "");
  EXPECT_NE(ReadError("path: []\n").find("needs at least one keyframe"), std::string::npos);
}

TEST(KeyframePath, EchoesWhatItReads) {
  const Moving m = ReadFieldsOver(
      ConfigNode::LoadString("path: [{t: 0.5, position: [1, 2, 3]}]\n", "k.yaml"), Moving{});
  const nlohmann::json j = FieldsToJson(m);
  EXPECT_EQ(j.dump(), R"({"path":[{"position":[1.0,2.0,3.0],"t":0.5}]})");
}

}  // namespace
}  // namespace vfg::cosim
