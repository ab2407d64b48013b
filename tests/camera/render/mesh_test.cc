#include "camera/render/mesh.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "core/error.h"
#include "support/temp_dirs.h"

namespace vfg::cam {
namespace {

// Every triangle faces away from the origin (true for convex shapes around it), and its vertex
// normals lean the same way as its face.
void ExpectOutwardAroundOrigin(const Mesh& mesh) {
  ASSERT_NO_THROW(mesh.Validate());
  for (int t = 0; t < mesh.TriangleCount(); ++t) {
    const std::uint32_t* i = &mesh.indices[3 * static_cast<std::size_t>(t)];
    const Eigen::Vector3f a = mesh.positions[i[0]], b = mesh.positions[i[1]],
                          c = mesh.positions[i[2]];
    const Eigen::Vector3f face = (b - a).cross(c - a);
    EXPECT_GT(face.dot((a + b + c) / 3.0f), 0.0f) << "triangle " << t;
    for (int k = 0; k < 3; ++k) EXPECT_GT(face.dot(mesh.normals[i[k]]), 0.0f);
  }
}

// Largest inward distance of the facets from a surface, given its "radius" function, sampled
// on a barycentric grid.
double SampledFacetError(const Mesh& mesh,
                         const std::function<double(const Eigen::Vector3f&)>& radius) {
  double worst = 0.0;
  const int n = 24;
  for (std::size_t t = 0; t < mesh.indices.size(); t += 3) {
    const Eigen::Vector3f a = mesh.positions[mesh.indices[t]];
    const Eigen::Vector3f b = mesh.positions[mesh.indices[t + 1]];
    const Eigen::Vector3f c = mesh.positions[mesh.indices[t + 2]];
    for (int i = 0; i <= n; ++i)
      for (int j = 0; i + j <= n; ++j) {
        const Eigen::Vector3f p = a + (b - a) * (float(i) / n) + (c - a) * (float(j) / n);
        worst = std::max(worst, 1.0 - radius(p));
      }
  }
  return worst;
}

TEST(Mesh, PrimitivesAreClosedOutwardAndWithinTheirFacetError) {
  ExpectOutwardAroundOrigin(UnitBoxMesh());
  EXPECT_EQ(UnitBoxMesh().TriangleCount(), 12);
  for (int slices : {8, 24, 64}) {
    const Mesh sphere = UnitSphereMesh(slices, slices / 2);
    ExpectOutwardAroundOrigin(sphere);
    const double sampled =
        SampledFacetError(sphere, [](const Eigen::Vector3f& p) { return p.norm(); });
    EXPECT_LE(sampled, UnitSphereFacetError(slices, slices / 2) * 1.001 + 1e-6);
    EXPECT_GE(sampled, UnitSphereFacetError(slices, slices / 2) * 0.9);
    const Mesh cylinder = UnitCylinderMesh(slices);
    ExpectOutwardAroundOrigin(cylinder);
    const double side = SampledFacetError(cylinder, [](const Eigen::Vector3f& p) {
      // Only side points (caps lie exactly on their planes).
      return std::abs(std::abs(p.z()) - 0.5f) < 1e-6f ? 1.0 : p.head<2>().norm();
    });
    EXPECT_NEAR(side, UnitCylinderFacetError(slices), 1e-3 * UnitCylinderFacetError(slices) + 1e-6);
  }
}

TEST(Mesh, LoadsThePrismFlatShadedAndOutward) {
  const Mesh prism = LoadObjMesh(std::string(VFGRASP_SOURCE_ROOT) + "/assets/prism.obj");
  EXPECT_EQ(prism.TriangleCount(), 8);
  EXPECT_EQ(prism.positions.size(), 24u);
  ExpectOutwardAroundOrigin(prism);
}

TEST(Mesh, ObjErrorsNameFileAndLine) {
  const std::filesystem::path file = vfg::testing::TempPath("vfgrasp_mesh_test_bad.obj");
  {
    std::ofstream out(file);
    out << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 9\n";
  }
  try {
    LoadObjMesh(file);
    ADD_FAILURE() << "no error";
  } catch (const vfg::Error& e) {
    EXPECT_NE(std::string(e.what()).find("vfgrasp_mesh_test_bad.obj:5"), std::string::npos)
        << e.what();
  }
  std::filesystem::remove(file);
  EXPECT_THROW(LoadObjMesh("/nonexistent/mesh.obj"), vfg::Error);
}

}  // namespace
}  // namespace vfg::cam
