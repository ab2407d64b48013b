#include "model/object_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>

#include "core/error.h"
#include "model/mass_properties.h"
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

// An OBJ cube of side 2a centred on `c`, outward.
std::string CubeObj(double a, const Eigen::Vector3d& c = Eigen::Vector3d::Zero()) {
  std::string s;
  for (int i = 0; i < 8; ++i)
    s += "v " + std::to_string(c.x() + (i & 1 ? a : -a)) + " " +
         std::to_string(c.y() + (i & 2 ? a : -a)) + " " + std::to_string(c.z() + (i & 4 ? a : -a)) +
         "\n";
  return s +
         "f 1 3 2\nf 2 3 4\nf 5 6 7\nf 6 8 7\nf 1 2 5\nf 2 6 5\nf 3 7 4\nf 4 7 8\nf 1 5 3\n"
         "f 3 5 7\nf 2 4 6\nf 4 8 6\n";
}

std::string UrdfOf(const std::string& mesh, const std::string& extra = "") {
  return "<robot name=\"o\"><link name=\"o\">" + extra + "<collision><geometry><mesh filename=\"" +
         mesh + "\"/></geometry></collision>" + "</link></robot>";
}

TEST(ObjectModel, WithoutAnInertialTheMeshGivesMassAndInertiaAtTheDefaultDensity) {
  const auto dir = testing::FreshDir("object_no_inertial");
  testing::WriteFile(dir / "cube.obj", CubeObj(0.5));  // 1 m cube in millimetres: scale 0.05
  const RigidObjectModel obj = LoadObjectUrdf(
      testing::WriteFile(dir / "o.urdf", UrdfOf("cube.obj\" scale=\"0.05 0.05 0.05")));
  const double side = 0.05, m = kDefaultDensity * side * side * side;
  EXPECT_NEAR(obj.mass, m, 1e-12);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(obj.inertia_diag[i], m * side * side / 6, 1e-15);
  EXPECT_EQ(obj.faces.size(), 6u);
}

TEST(ObjectModel, AFrameOffTheCentreOfMassIsRefusedUntilSupported) {
  const auto dir = testing::FreshDir("object_off_com");
  testing::WriteFile(dir / "cube.obj", CubeObj(0.02, Eigen::Vector3d(0.01, 0, 0)));
  try {
    LoadObjectUrdf(testing::WriteFile(dir / "o.urdf", UrdfOf("cube.obj")));
    FAIL();
  } catch (const vfg::Error& e) {
    EXPECT_NE(std::string(e.what()).find("cube.obj: the mesh frame is not principal"),
              std::string::npos)
        << e.what();
  }
}

TEST(ObjectModel, AnInwardMeshIsRefusedEvenWithAnInertial) {
  const auto dir = testing::FreshDir("object_inward");
  std::string obj = CubeObj(0.02);
  for (std::size_t at = obj.find("f "); at != std::string::npos; at = obj.find("f ", at + 1)) {
    const std::size_t end = obj.find('\n', at);
    std::istringstream s(obj.substr(at + 2, end - at - 2));
    int a, b, c;
    s >> a >> b >> c;
    obj.replace(at, end - at,
                "f " + std::to_string(a) + " " + std::to_string(c) + " " + std::to_string(b));
  }
  testing::WriteFile(dir / "cube.obj", obj);
  const std::string inertial =
      "<inertial><mass value=\"1\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" "
      "izz=\"1\"/></inertial>";
  try {
    LoadObjectUrdf(testing::WriteFile(dir / "o.urdf", UrdfOf("cube.obj", inertial)));
    FAIL();
  } catch (const vfg::Error& e) {
    EXPECT_NE(std::string(e.what()).find("normals point inward"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vfg::model
