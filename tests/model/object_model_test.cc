#include "model/object_model.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "support/paper_fixture.h"

namespace vfg::model {
namespace {

TEST(ObjectModel, PrismMatchesTable1AndTheDerivedGeometry) {
  const RigidObjectModel prism = testing::PaperPrism();
  EXPECT_DOUBLE_EQ(prism.mass, 0.037);
  EXPECT_EQ(prism.inertia_diag, Eigen::Vector3d(1.273e-3, 0.193e-3, 1.148e-3));
  ASSERT_EQ(prism.faces.size(), 5u);  // three side faces and two end caps
  const double s15 = std::sin(M_PI / 12), c15 = std::cos(M_PI / 12);
  // Y_i of Table 1 (Y_1 = H/3 = 0.0927 from the exact geometry; printed 0.092).
  const int f1 = prism.NearestFace(Eigen::Vector3d(0, 0, -1));
  const int f2 = prism.NearestFace(Eigen::Vector3d(c15, 0, s15));
  const int f3 = prism.NearestFace(Eigen::Vector3d(-c15, 0, s15));
  EXPECT_NEAR(prism.faces[f1].offset, 0.0927, 1e-4);
  EXPECT_NEAR(prism.faces[f2].offset, 0.048, 1e-7);
  EXPECT_NEAR(prism.faces[f3].offset, 0.048, 1e-7);
  // External angles 105, 105, 150 deg between the side faces' normals.
  EXPECT_NEAR(std::acos(prism.faces[f1].normal.dot(prism.faces[f2].normal)) * 180 / M_PI, 105,
              1e-5);
  EXPECT_NEAR(std::acos(prism.faces[f2].normal.dot(prism.faces[f3].normal)) * 180 / M_PI, 150,
              1e-5);
  // The mesh's volume centroid is the body origin (the inertial origin).
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  double volume = 0;
  for (const auto& t : prism.mesh.triangles) {
    const Eigen::Vector3d a = prism.mesh.vertices[t[0]], b = prism.mesh.vertices[t[1]],
                          c = prism.mesh.vertices[t[2]];
    const double v = a.dot(b.cross(c)) / 6.0;
    volume += v;
    centroid += v * (a + b + c) / 4.0;
  }
  EXPECT_GT(volume, 0.0);  // outward winding
  EXPECT_LT((centroid / volume).norm(), 1e-7);
}

TEST(ObjectModel, MissingMeshIsAClearError) {
  const auto dir = testing::FreshDir("object_urdf");
  const auto file = testing::WriteFile(dir / "o.urdf", R"(<robot name="o"><link name="o">
  <inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
  <collision><geometry><mesh filename="missing.obj"/></geometry></collision></link></robot>)");
  try {
    LoadObjectUrdf(file);
    FAIL();
  } catch (const vfg::Error& e) {
    EXPECT_NE(std::string(e.what()).find("missing.obj"), std::string::npos);
  }
}

}  // namespace
}  // namespace vfg::model
