#include "camera/tag_placement.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "camera/inscribed_rectangle.h"
#include "camera/tag_layout_yaml.h"
#include "camera/tag_surface_check.h"
#include "core/error.h"
#include "support/temp_dirs.h"

namespace vfg::cam {
namespace {

// A closed prism: the counter-clockwise polygon `outline` (z = 0 .. height), outward triangles;
// the caps are fans from the outline's first vertex (the polygon must be star-shaped from it).
SurfaceMesh Extrude(const std::vector<Eigen::Vector2d>& outline, double height) {
  SurfaceMesh m;
  const int n = static_cast<int>(outline.size());
  for (double z : {0.0, height})
    for (const Eigen::Vector2d& p : outline) m.vertices.emplace_back(p.x(), p.y(), z);
  for (int i = 1; i + 1 < n; ++i) {
    m.triangles.push_back({0, i + 1, i});          // bottom, normal -z
    m.triangles.push_back({n, n + i, n + i + 1});  // top, normal +z
  }
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    m.triangles.push_back({i, j, n + j});
    m.triangles.push_back({i, n + j, n + i});
  }
  return m;
}

SurfaceMesh Box(double x, double y, double z) {
  SurfaceMesh m = Extrude({{0, 0}, {x, 0}, {x, y}, {0, y}}, z);
  for (Eigen::Vector3d& v : m.vertices) v -= Eigen::Vector3d(x, y, z) / 2;  // centred
  return m;
}

SurfaceMesh Cylinder(double radius, double height, int facets) {
  std::vector<Eigen::Vector2d> outline;
  for (int i = 0; i < facets; ++i)
    outline.emplace_back(radius * std::cos(2 * M_PI * i / facets),
                         radius * std::sin(2 * M_PI * i / facets));
  return Extrude(outline, height);
}

// The tag's quiet-zone corners and edge midpoints in the object frame, on the face plane.
std::vector<Eigen::Vector3d> BorderPoints(const TagLayout& layout, const TagPlacement& tag) {
  std::vector<Eigen::Vector3d> points;
  const double h = 0.5 * tag.size_m * 10.0 / 8.0;
  for (int i = -4; i <= 4; ++i)
    for (int j = -4; j <= 4; ++j)
      if (std::abs(i) == 4 || std::abs(j) == 4)
        points.push_back(tag.X_OT * Eigen::Vector3d(h * i / 4, h * j / 4, layout.surface_offset_m));
  return points;
}

TEST(TagPlacement, BoxGetsOneCentredTagPerFaceOfTheLargestSizeThatFits) {
  const double x = 0.06, y = 0.04, z = 0.03, margin = 0.002;
  AutoTagOptions o;
  o.margin_m = margin;
  const TagLayout layout = PlaceTags(Box(x, y, z), o);
  ASSERT_EQ(layout.tags.size(), 6u);
  EXPECT_NO_THROW(layout.Validate());
  const Eigen::Vector3d half(x / 2, y / 2, z / 2);
  for (const TagPlacement& tag : layout.tags) {
    const Eigen::Vector3d n = -tag.X_OT.linear().col(2);
    Eigen::Index axis = 0;
    n.cwiseAbs().maxCoeff(&axis);
    EXPECT_NEAR(std::abs(n[axis]), 1.0, 1e-12) << tag.id;
    // Outward: the normal points away from the centre, the tag floats on its face, centred.
    const Eigen::Vector3d expected_centre = (half[axis] + layout.surface_offset_m) *
                                            std::copysign(1.0, n[axis]) *
                                            Eigen::Vector3d::Unit(axis);
    EXPECT_NEAR((tag.X_OT.translation() - expected_centre).norm(), 0.0, 1e-9) << tag.id;
    // Closed form: the shorter side of the face, less the margins, holds 1.25 tag edges.
    double sides[2], k = 0;
    for (int i = 0; i < 3; ++i)
      if (i != axis) sides[static_cast<int>(k++)] = 2 * half[i];
    EXPECT_NEAR(tag.size_m, (std::min(sides[0], sides[1]) - 2 * margin) / 1.25, 1e-9) << tag.id;
    for (const Eigen::Vector3d& p : BorderPoints(layout, tag))
      for (int i = 0; i < 3; ++i)
        if (i != axis) {
          EXPECT_LE(std::abs(p[i]), half[i] - margin + 1e-9) << tag.id;
        }
  }
  EXPECT_EQ(layout.tags.front().size_m, layout.tags[1].size_m);  // the two largest faces first
  EXPECT_TRUE(TagSurfaceProblems(layout, Box(x, y, z), FindPlanarRegions(Box(x, y, z))).empty());
}

TEST(TagPlacement, SeveralTagsPerFaceSitSideBySideAndMaxSizeCapsThem) {
  AutoTagOptions o;
  o.max_size_m = 0.01;
  o.per_face = 3;
  const TagLayout layout = PlaceTags(Box(0.06, 0.04, 0.03), o);
  int on_first = 0;
  for (const TagPlacement& t : layout.tags) {
    EXPECT_DOUBLE_EQ(t.size_m, 0.01);
    on_first += t.face == "face0";
  }
  EXPECT_EQ(on_first, 3);  // 0.06 m long: 4 would fit at a pitch of 0.0145 m, 3 are asked for
  EXPECT_NEAR(layout.tags[0].position.x(), -0.0145, 1e-12);
  EXPECT_NEAR(layout.tags[2].position.x(), 0.0145, 1e-12);
  EXPECT_NO_THROW(layout.Validate());
}

TEST(TagPlacement, CylinderGetsTagsOnItsCapsOnly) {
  const double r = 0.03;
  const SurfaceMesh mesh = Cylinder(r, 0.08, 64);
  const std::vector<PlanarRegion> regions = FindPlanarRegions(mesh);
  EXPECT_EQ(regions.size(), 66u);  // 64 facets, 2 caps
  const TagLayout layout = PlaceTags(regions, AutoTagOptions{});
  ASSERT_EQ(layout.tags.size(), 2u);
  // The largest square in the 64-gon lies between those in its inner and outer circles.
  const double lo = (r * std::cos(M_PI / 64) * std::sqrt(2.0) - 0.004) / 1.25;
  const double hi = (r * std::sqrt(2.0) - 0.004) / 1.25;
  for (const TagPlacement& t : layout.tags) {
    EXPECT_NEAR(std::abs(t.X_OT.linear()(2, 2)), 1.0, 1e-12);  // z_T along the axis
    EXPECT_GT(t.size_m, lo - 0.06 / 128) << "within a raster cell of the best";
    EXPECT_LE(t.size_m, hi + 1e-9);
  }
  EXPECT_TRUE(TagSurfaceProblems(layout, mesh, regions).empty());
  AutoTagOptions big;
  big.min_size_m = 0.04;
  try {
    PlaceTags(regions, big);
    FAIL() << "a 0.04 m tag cannot fit";
  } catch (const vfg::Error& e) {
    EXPECT_NE(std::string(e.what()).find("no flat region of the mesh holds a tag of 0.04 m"),
              std::string::npos)
        << e.what();
  }
}

// The L: a 0.1 x 0.03 bar along x and a 0.03 x 0.08 bar along y, meeting at the origin.
bool InL(const Eigen::Vector2d& p) {
  const double e = 1e-9;
  const bool in_x = p.x() >= -e && p.x() <= 0.1 + e && p.y() >= -e && p.y() <= 0.03 + e;
  const bool in_y = p.x() >= -e && p.x() <= 0.03 + e && p.y() >= -e && p.y() <= 0.08 + e;
  return in_x || in_y;
}

TEST(TagPlacement, LShapedFaceGetsARectangleInsideItsNonConvexOutline) {
  const SurfaceMesh mesh =
      Extrude({{0, 0}, {0.1, 0}, {0.1, 0.03}, {0.03, 0.03}, {0.03, 0.08}, {0, 0.08}}, 0.2);
  const std::vector<PlanarRegion> regions = FindPlanarRegions(mesh);
  const PlanarRegion* top = RegionByNormal(regions, Eigen::Vector3d::UnitZ());
  ASSERT_NE(top, nullptr);
  EXPECT_NEAR(top->area, 0.1 * 0.03 + 0.03 * 0.05, 1e-12);
  const std::optional<InscribedRectangle> r = BestInscribedRectangle(*top);
  ASSERT_TRUE(r);
  // The largest rectangle is the long bar (its convex hull would hold a far larger one).
  EXPECT_NEAR(r->length * r->width, 0.1 * 0.03, 1e-9);
  const Eigen::Vector2d across(-r->axis.y(), r->axis.x());
  for (int i : {-1, 1})
    for (int j : {-1, 1}) {
      const Eigen::Vector2d corner =
          r->centre + 0.5 * i * r->length * r->axis + 0.5 * j * r->width * across;
      EXPECT_TRUE(InL(top->ToObject(corner).head<2>())) << corner.transpose();
    }
  // A tag on the top face with its quiet zone lies inside the L.
  AutoTagOptions o;
  o.margin_m = 0.001;
  const TagLayout layout = PlaceTags(regions, o);
  bool on_top = false;
  for (const TagPlacement& t : layout.tags) {
    if (t.X_OT.linear()(2, 2) > -0.999) continue;  // z_T = -z: the top face
    on_top = true;
    for (const Eigen::Vector3d& p : BorderPoints(layout, t))
      EXPECT_TRUE(InL(p.head<2>())) << p.transpose();
    EXPECT_NEAR(t.size_m, (0.03 - 0.002) / 1.25, 1e-9);
  }
  EXPECT_TRUE(on_top);
  // A square across the notch (inside the convex hull, not the L) is refused by the check.
  TagLayout across_notch = layout;
  for (TagPlacement& t : across_notch.tags)
    if (t.X_OT.linear()(2, 2) < -0.999) t.X_OT.translation() = Eigen::Vector3d(0.05, 0.05, 0.2005);
  const std::vector<std::string> problems = TagSurfaceProblems(across_notch, mesh, regions);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("outside the mesh's flat region"), std::string::npos) << problems[0];
}

TEST(TagPlacement, WrittenLayoutReadsBackToTheSameLayout) {
  AutoTagOptions o;
  o.per_face = 2;
  o.first_id = 40;
  const TagLayout placed = PlaceTags(Cylinder(0.05, 0.2, 32), o);
  const std::filesystem::path dir = vfg::testing::TempPath("vfg_tag_placement");
  std::filesystem::create_directories(dir);
  WriteTagLayoutYaml(placed, dir / "layout.yaml", "placed by a test\non a 32-facet cylinder");
  const TagLayout read = LoadTagLayout(dir / "layout.yaml");
  std::filesystem::remove_all(dir);
  ASSERT_EQ(read.faces.size(), placed.faces.size());
  ASSERT_EQ(read.tags.size(), placed.tags.size());
  EXPECT_EQ(read.surface_offset_m, placed.surface_offset_m);
  for (std::size_t i = 0; i < read.faces.size(); ++i) {
    EXPECT_EQ(read.faces[i].name, placed.faces[i].name);
    EXPECT_EQ(read.faces[i].origin, placed.faces[i].origin);
    EXPECT_NEAR((read.faces[i].normal - placed.faces[i].normal).norm(), 0.0, 1e-15);
    EXPECT_NEAR((read.faces[i].u_axis - placed.faces[i].u_axis).norm(), 0.0, 1e-15);
    EXPECT_EQ(read.faces[i].outline, placed.faces[i].outline);
  }
  for (std::size_t i = 0; i < read.tags.size(); ++i) {
    EXPECT_EQ(read.tags[i].id, placed.tags[i].id);
    EXPECT_EQ(read.tags[i].face, placed.tags[i].face);
    EXPECT_EQ(read.tags[i].size_m, placed.tags[i].size_m);
    EXPECT_EQ(read.tags[i].position, placed.tags[i].position);
    EXPECT_NEAR((read.tags[i].X_OT.matrix() - placed.tags[i].X_OT.matrix()).norm(), 0.0, 1e-15);
  }
  EXPECT_EQ(placed.tags.front().id, 40);
}

TEST(TagPlacement, AFaceNamedByItsNormalIsPlacedAtItsInscribedCentre) {
  const std::filesystem::path dir = vfg::testing::TempPath("vfg_tag_normal_face");
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "layout.yaml") << R"(
family: tag36h11
faces:
  - {name: bottom, normal: [0, 0, -1]}
tags:
  - {id: 3, face: bottom, size: 0.02}
  - {id: 4, face: bottom, size: 0.01, position: [0.02, 0]}
)";
  TagLayout layout = LoadTagLayout(dir / "layout.yaml");
  std::filesystem::remove_all(dir);
  const SurfaceMesh box = Box(0.06, 0.04, 0.03);
  const std::vector<PlanarRegion> regions = FindPlanarRegions(box);
  ResolveMeshFaces(layout, regions);
  EXPECT_NO_THROW(layout.Validate());
  EXPECT_NEAR((layout.tags[0].X_OT.translation() - Eigen::Vector3d(0, 0, -0.015)).norm(), 0.0,
              1e-9);
  EXPECT_NEAR(std::abs(layout.faces[0].u_axis.x()), 1.0, 1e-12);  // along the face's length
  EXPECT_TRUE(TagSurfaceProblems(layout, box, regions).empty());
  TagLayout no_face = layout;
  no_face.faces[0] = ObjectFace{};
  no_face.faces[0].name = "bottom";
  no_face.faces[0].normal = Eigen::Vector3d(1, 1, 0).normalized();
  no_face.faces[0].from_mesh = true;
  EXPECT_THROW(ResolveMeshFaces(no_face, regions), vfg::Error);
}

TEST(TagSurfaceCheck, RefusesALayoutShiftedOffTheMesh) {
  const SurfaceMesh box = Box(0.06, 0.04, 0.03);
  const std::vector<PlanarRegion> regions = FindPlanarRegions(box);
  TagLayout layout = PlaceTags(regions, AutoTagOptions{});
  for (ObjectFace& f : layout.faces) f.origin += Eigen::Vector3d(0.1, 0, 0);
  layout.Derive();
  const std::vector<std::string> problems = TagSurfaceProblems(layout, box, regions);
  ASSERT_EQ(problems.size(), layout.tags.size());
  // The tag on the +x face floats 100 mm off it; the one on the +z face lies in its plane,
  // 100 mm - 0.03 m outside it.
  bool saw_off = false;
  for (const std::string& p : problems)
    saw_off = saw_off || p.find("100.00 mm from the mesh") != std::string::npos;
  EXPECT_TRUE(saw_off) << problems[0];
  try {
    CheckTagsOnSurface(layout, box, regions, "layout.yaml");
    FAIL();
  } catch (const vfg::Error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("layout.yaml: tag 0: ", 0), 0u) << e.what();
    EXPECT_NE(std::string(e.what()).find("and 5 more"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vfg::cam
