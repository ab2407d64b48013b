#include "model/mesh_checks.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "core/error.h"
#include "support/paper_fixture.h"

namespace vfg::model {
namespace {

// A unit cube of side 0.1 m centred on `c`, outward.
TriangleMesh Cube(const Eigen::Vector3d& c = Eigen::Vector3d::Zero()) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i)
    m.vertices.push_back(c +
                         0.05 * Eigen::Vector3d(i & 1 ? 1 : -1, i & 2 ? 1 : -1, i & 4 ? 1 : -1));
  m.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                 {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return m;
}

std::string ErrorOf(const TriangleMesh& mesh) {
  try {
    CheckSolidMesh(mesh, MassSource::Density(1000), "part.stl");
  } catch (const vfg::Error& e) {
    return e.what();
  }
  return "no error";
}

#define EXPECT_ERROR(mesh, words)                           \
  do {                                                      \
    const std::string what = ErrorOf(mesh);                 \
    EXPECT_EQ(what.rfind("part.stl: ", 0), 0u) << what;     \
    EXPECT_NE(what.find(words), std::string::npos) << what; \
  } while (false)

TEST(MeshChecks, ClosedOutwardMeshesPass) {
  EXPECT_EQ(ErrorOf(Cube()), "no error");
  const MeshMassProperties p = CheckSolidMesh(Cube(), MassSource::Density(1000), "cube");
  EXPECT_NEAR(p.mass, 1.0, 1e-12);
  EXPECT_EQ(ErrorOf(testing::PaperPrism().mesh), "no error");
}

TEST(MeshChecks, OpenNonManifoldAndInconsistentMeshesAreRefused) {
  TriangleMesh open = Cube();
  open.triangles.pop_back();
  EXPECT_ERROR(open, "the mesh is open");
  TriangleMesh extra = Cube();
  extra.vertices.emplace_back(0.0, 0.0, 0.3);
  extra.triangles.push_back({4, 5, 8});
  extra.triangles.push_back({5, 4, 8});  // a fin on the edge 4-5
  EXPECT_ERROR(extra, "not manifold");
  TriangleMesh flipped = Cube();
  std::swap(flipped.triangles[0][1], flipped.triangles[0][2]);
  EXPECT_ERROR(flipped, "wind inconsistently");
}

TEST(MeshChecks, ZeroAndNegativeVolumeAreRefused) {
  TriangleMesh flat;
  flat.vertices = {{0, 0, 0}, {0.1, 0, 0}, {0, 0.1, 0}};
  flat.triangles = {{0, 1, 2}, {0, 2, 1}};  // closed, both sides of one triangle
  EXPECT_ERROR(flat, "encloses no volume");
  TriangleMesh inward = Cube();
  for (auto& t : inward.triangles) std::swap(t[1], t[2]);
  EXPECT_ERROR(inward, "normals point inward (volume -0.001 m^3)");
}

TEST(MeshChecks, AMeshFarFromItsOriginIsRefused) {
  // Bounding radius of the cube: 0.0866 m; 10 radii is 0.866 m.
  EXPECT_EQ(ErrorOf(Cube(Eigen::Vector3d(0.8, 0, 0))), "no error");
  EXPECT_ERROR(Cube(Eigen::Vector3d(0.9, 0, 0)), "far from its own origin");
}

}  // namespace
}  // namespace vfg::model
