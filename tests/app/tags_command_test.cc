// `vfgrasp tags OBJECT --out layout.yaml`: the layout it writes is what a scenario's `tags: auto`
// places (read back through `camera.tags: FILE`), a cylinder gets tags on its caps only, an
// object with no flat region big enough says so, and --out never overwrites silently.

#include "app/tags_command.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/error.h"
#include "cosim/scenario.h"
#include "support/paper_fixture.h"

namespace vfg::app {
namespace {

namespace fs = std::filesystem;

const fs::path kFig4 = testing::SourceRoot() / "experiments" / "fig4.yaml";
const std::string kPrismOptions = "{max_size_m: 0.1, per_face: 2, first_id: 3}";

// The command's stdout (and its exit code through *code); throws what the command throws.
std::string RunTags(const TagsOptions& o, int* code = nullptr) {
  ::testing::internal::CaptureStdout();
  int c = -1;
  try {
    c = TagsCommand(o);
  } catch (...) {
    ::testing::internal::GetCapturedStdout();
    throw;
  }
  if (code) *code = c;
  return ::testing::internal::GetCapturedStdout();
}

TagsOptions Options(const fs::path& object, const fs::path& out = {}) {
  TagsOptions o;
  o.object = object;
  o.out = out;
  o.out_given = !out.empty();
  return o;
}

TEST(TagsCommand, TheWrittenLayoutLoadsAsTheTagsAutoPlaces) {
  const fs::path dir = testing::FreshDir("tags_command_layout");
  TagsOptions o = Options(testing::Asset("prism.urdf"), dir / "layout.yaml");
  o.auto_options = kPrismOptions;
  int code = -1;
  const std::string report = RunTags(o, &code);
  EXPECT_EQ(code, 0);
  EXPECT_NE(report.find("planar regions: 5"), std::string::npos) << report;
  EXPECT_NE(report.find("8 on 5 faces"), std::string::npos) << report;
  const cosim::Scenario from_file = cosim::LoadScenario(
      kFig4, std::vector<std::string>{"camera.tags=" + (dir / "layout.yaml").string()});
  const cosim::Scenario placed = cosim::LoadScenario(
      kFig4, std::vector<std::string>{"camera.tags={auto: " + kPrismOptions + "}"});
  const cam::TagLayout& a = from_file.main_camera().tags;
  const cam::TagLayout& b = placed.main_camera().tags;
  ASSERT_EQ(a.tags.size(), 8u);
  ASSERT_EQ(a.tags.size(), b.tags.size());
  EXPECT_EQ(a.surface_offset_m, b.surface_offset_m);
  for (std::size_t i = 0; i < a.tags.size(); ++i) {
    EXPECT_EQ(a.tags[i].id, b.tags[i].id);
    EXPECT_EQ(a.tags[i].id, 3 + static_cast<int>(i));
    EXPECT_EQ(a.tags[i].size_m, b.tags[i].size_m);
    EXPECT_LT((a.tags[i].X_OT.matrix() - b.tags[i].X_OT.matrix()).norm(), 1e-12) << i;
  }
  fs::remove_all(dir);
}

TEST(TagsCommand, TheShippedCylinderGetsTagsOnItsCapsOnly) {
  const fs::path dir = testing::FreshDir("tags_command_cylinder");
  RunTags(Options(testing::Asset("objects/cylinder/cylinder.urdf"), dir / "cylinder_tags.yaml"));
  const cam::TagLayout layout = cam::LoadTagLayout(dir / "cylinder_tags.yaml");
  ASSERT_EQ(layout.tags.size(), 2u);
  for (const cam::TagPlacement& t : layout.tags) {
    const Eigen::Vector3d normal = -t.X_OT.linear().col(2);  // z_T points into the face
    EXPECT_NEAR(std::abs(normal.z()), 1.0, 1e-9) << t.id;    // the caps: the axis is z
  }
  fs::remove_all(dir);
}

// A closed 64-facet cylinder of radius r and height h along z, as OBJ text.
std::string CylinderObj(double r, double h) {
  const int n = 64;
  std::string text;
  for (int i = 0; i < n; ++i)
    for (double z : {-h / 2, h / 2})
      text += "v " + std::to_string(r * std::cos(2 * M_PI * i / n)) + " " +
              std::to_string(r * std::sin(2 * M_PI * i / n)) + " " + std::to_string(z) + "\n";
  text += "v 0 0 " + std::to_string(-h / 2) + "\nv 0 0 " + std::to_string(h / 2) + "\n";
  for (int i = 0; i < n; ++i) {
    const int b0 = 2 * i + 1, t0 = b0 + 1, b1 = 2 * ((i + 1) % n) + 1, t1 = b1 + 1;
    text += "f " + std::to_string(b0) + " " + std::to_string(b1) + " " + std::to_string(t1) + "\n";
    text += "f " + std::to_string(b0) + " " + std::to_string(t1) + " " + std::to_string(t0) + "\n";
    text += "f " + std::to_string(2 * n + 1) + " " + std::to_string(b1) + " " + std::to_string(b0) +
            "\n";
    text += "f " + std::to_string(2 * n + 2) + " " + std::to_string(t0) + " " + std::to_string(t1) +
            "\n";
  }
  return text;
}

TEST(TagsCommand, AnObjectWithNoFlatRegionBigEnoughSaysSoAndWritesNothing) {
  const fs::path dir = testing::FreshDir("tags_command_none");
  // A rod: caps of radius 5 mm hold no 10 mm tag, its 64 side facets are 0.5 mm wide.
  const fs::path rod = testing::WriteFile(dir / "rod.obj", CylinderObj(0.005, 0.2));
  int code = -1;
  const std::string report = RunTags(Options(rod), &code);
  EXPECT_EQ(code, 0);  // without --out: the report, and why there are no tags
  EXPECT_NE(report.find("no tags placed: tags: auto: no flat region of the mesh holds a tag"),
            std::string::npos)
      << report;
  try {
    RunTags(Options(rod, dir / "rod_tags.yaml"));
    ADD_FAILURE() << "a layout with no tags was written";
  } catch (const vfg::Error& e) {
    EXPECT_EQ(std::string(e.what()).rfind(rod.string() + ": tags: auto: no flat region", 0), 0u)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(dir / "rod_tags.yaml"));
  fs::remove_all(dir);
}

TEST(TagsCommand, OutNeverReplacesAFileSilentlyNorWritesIntoAFolderOrAMissingOne) {
  const fs::path dir = testing::FreshDir("tags_command_out");
  const fs::path prism = testing::Asset("prism.urdf");
  const fs::path kept = testing::WriteFile(dir / "mine.yaml", "precious\n");
  const auto error = [&](const fs::path& out, bool force = false) {
    TagsOptions o = Options(prism, out);
    o.force = force;
    try {
      RunTags(o);
    } catch (const vfg::Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error(kept).find("is an existing file"), std::string::npos);
  EXPECT_EQ(testing::ReadFile(kept), "precious\n");
  EXPECT_NE(error(dir).find("is a folder"), std::string::npos);
  EXPECT_NE(error(dir / "gone" / "x.yaml").find("does not exist"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "gone"));
  EXPECT_EQ(error(kept, true), "");  // --force replaces it
  EXPECT_NE(testing::ReadFile(kept).find("family: tag36h11"), std::string::npos);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace vfg::app
