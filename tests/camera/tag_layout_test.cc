#include "camera/tag_layout.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "support/temp_dirs.h"

namespace vfg::cam {
namespace {

const std::filesystem::path kLayout =
    std::filesystem::path(VFGRASP_SOURCE_ROOT) / "assets" / "prism_tags.yaml";

TEST(TagLayout, PrismLayoutPutsTagsFlatOnTheirFaces) {
  const TagLayout layout = LoadTagLayout(kLayout);
  ASSERT_EQ(layout.tags.size(), 8u);
  for (const TagPlacement& tag : layout.tags) {
    const ObjectFace* face = layout.FindFace(tag.face);
    ASSERT_NE(face, nullptr);
    // z_T points into the face; the corners lie on the face plane (plus the offset).
    EXPECT_NEAR((tag.X_OT.linear().col(2) + face->normal).norm(), 0.0, 1e-12);
    for (const Eigen::Vector3d& c : TagCornersInObject(tag))
      EXPECT_NEAR((c - face->origin).dot(face->normal), layout.surface_offset_m, 1e-12);
    EXPECT_NEAR(tag.X_OT.linear().determinant(), 1.0, 1e-12);
  }
}

TEST(TagLayout, CornersAreOrderedAsTheDetectorReportsThem) {
  const auto c = TagCornersInTag(0.1);
  EXPECT_EQ(c[0], Eigen::Vector3d(-0.05, 0.05, 0));
  EXPECT_EQ(c[1], Eigen::Vector3d(0.05, 0.05, 0));
  EXPECT_EQ(c[2], Eigen::Vector3d(0.05, -0.05, 0));
  EXPECT_EQ(c[3], Eigen::Vector3d(-0.05, -0.05, 0));
}

TEST(TagLayout, RejectsDuplicateIdsAndTagsOffTheFace) {
  const std::filesystem::path dir = vfg::testing::TempPath("vfg_tag_layout");
  std::filesystem::create_directories(dir);
  const auto write = [&](const std::string& text) {
    std::ofstream(dir / "layout.yaml") << text;
    return dir / "layout.yaml";
  };
  const std::string faces = R"(
family: tag36h11
faces:
  - {name: f, origin: [0, 0, 0], normal: [0, 0, 1], u_axis: [1, 0, 0], u_range: [-0.1, 0.1],
     v_range: [-0.1, 0.1]}
)";
  EXPECT_NO_THROW(
      LoadTagLayout(write(faces + "tags: [{id: 1, face: f, size: 0.1, position: [0, 0]}]")));
  EXPECT_THROW(LoadTagLayout(write(faces + "tags: [{id: 1, face: f, size: 0.1, position: [0, 0]},"
                                           " {id: 1, face: f, size: 0.01, position: [0, 0]}]")),
               ConfigError);
  EXPECT_THROW(
      LoadTagLayout(write(faces + "tags: [{id: 1, face: f, size: 0.1, position: [0.05, 0]}]")),
      ConfigError);
  EXPECT_THROW(
      LoadTagLayout(write(faces + "tags: [{id: 1, face: g, size: 0.1, position: [0, 0]}]")),
      ConfigError);
  // Errors about one entry of a list name it and its line.
  try {
    LoadTagLayout(write(faces + "tags:\n  - {id: 1, face: f, size: 0.1, position: [0, 0]}\n"
                                "  - {id: 1, face: f, size: 0.01, position: [0, 0]}\n"));
    ADD_FAILURE() << "no error for a tag id used twice";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "tags[1].id") << e.what();
    EXPECT_EQ(e.line(), 8) << e.what();
  }
  try {
    LoadTagLayout(write(faces + "tags: [{id: 1, face: f, size: 1.5, position: [0, 0]}]"));
    ADD_FAILURE() << "no error for a 1.5 m tag";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "tags[0].size") << e.what();
  }
}

TEST(TagLayout, LayoutsChangedInCodeAreValidatedAsFilesAre) {
  const TagLayout shipped = LoadTagLayout(kLayout);
  EXPECT_NO_THROW(shipped.Validate());
  TagLayout moved = shipped;
  moved.tags[2].position.x() += 1.0;  // off its face
  EXPECT_THROW(moved.Validate(), vfg::Error);
  TagLayout unknown = shipped;
  unknown.tags[0].face = "lid";
  try {
    unknown.Validate();
    ADD_FAILURE() << "no error for an unknown face";
  } catch (const vfg::Error& e) {
    EXPECT_NE(std::string(e.what()).find("no face named 'lid'"), std::string::npos) << e.what();
  }
  TagLayout big = shipped;
  big.tags[1].id = 600;
  EXPECT_THROW(big.Validate(), vfg::Error);
}

}  // namespace
}  // namespace vfg::cam
