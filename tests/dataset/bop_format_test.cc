// The BOP side of the files: the prism's model in millimetres in its bounding-box frame, its
// models_info against the prism's dimensions by hand, and JSON laid out as the toolkit does.

#include "dataset/bop_format.h"

#include <gtest/gtest.h>

#include <cmath>

#include "dataset_test_support.h"
#include "support/moved_object.h"

namespace vfg::dataset {
namespace {

// The prism (src/model/README.md, "The prism"): base b, height H of the isosceles cross-section,
// legs, length L.
constexpr double kBaseMm = 149.07976, kHeightMm = 278.18664, kLegMm = 288.0, kLengthMm = 601.0;

TEST(BopModel, PrismInMillimetresAboutItsBoundingBoxCentre) {
  const BopModel m = MakeBopModel(testing::PaperPrism());
  // Body frame at the centroid (H/3 above the base): the box centre is H/6 above it.
  EXPECT_NEAR(m.X_OM.translation().x(), 0.0, 1e-12);
  EXPECT_NEAR(m.X_OM.translation().y(), 0.0, 1e-12);
  EXPECT_NEAR(m.X_OM.translation().z() * 1e3, kHeightMm / 6, 1e-3);
  EXPECT_TRUE(m.X_OM.linear().isIdentity());
  EXPECT_NEAR(m.size_mm.x(), kBaseMm, 1e-3);
  EXPECT_NEAR(m.size_mm.y(), kLengthMm, 1e-9);
  EXPECT_NEAR(m.size_mm.z(), kHeightMm, 1e-3);
  EXPECT_TRUE(m.min_mm.isApprox(-0.5 * m.size_mm, 1e-12));
  // The farthest vertices: along the prism and across its longest chord (a leg).
  EXPECT_NEAR(m.diameter_mm, std::hypot(kLengthMm, kLegMm), 0.01);
  EXPECT_EQ(m.vertices_mm.size(), 24u);  // 8 triangles, flat shaded
}

// An object whose mesh frame F is off its COM and turned: the BOP model keeps F's axes (centred on
// the bounding box in F), and a BOP pose of it places the model's vertices where the body pose
// places the body mesh: X_WO X_OM p_M = X_WO p_O for every vertex (and p_M = p_F - centre).
TEST(BopModel, AnOffCentreObjectsModelIsInItsMeshFramesAxes) {
  const auto dir = testing::FreshDir("bop_off_com");
  const Eigen::Isometry3d X_FB = testing::OffCentrePose();
  const model::RigidObjectModel copy =
      model::LoadObjectUrdf(testing::WriteMovedBox(dir, X_FB, testing::CopyInertial::kFullTensor));
  const BopModel m = MakeBopModel(copy);
  // M's axes are F's: X_FM = X_OF^-1 X_OM is a pure translation (to the box centre in F).
  const Eigen::Isometry3d X_FM = copy.X_OF.inverse() * m.X_OM;
  EXPECT_LT((X_FM.linear() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  const model::TriangleMesh box = testing::BoxMesh();  // p_B; the file's p_F = X_FB p_B
  Eigen::Vector3d lo = X_FB * box.vertices[0], hi = lo;
  for (const Eigen::Vector3d& v : box.vertices)
    lo = lo.cwiseMin(X_FB * v), hi = hi.cwiseMax(X_FB * v);
  EXPECT_LT((X_FM.translation() - 0.5 * (lo + hi)).norm(), 1e-12);
  EXPECT_LT((m.size_mm - 1e3 * (hi - lo)).norm(), 1e-9);
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  X_WO.linear() = Eigen::AngleAxisd(1.1, Eigen::Vector3d(0.3, -1, 0.2).normalized()).matrix();
  X_WO.translation() = Eigen::Vector3d(0.1, 0.6, 0.9);
  ASSERT_EQ(m.vertices_mm.size(), 3 * copy.mesh.triangles.size());
  for (std::size_t t = 0; t < copy.mesh.triangles.size(); ++t)
    for (int c = 0; c < 3; ++c) {
      const Eigen::Vector3d p_O = copy.mesh.vertices[copy.mesh.triangles[t][c]];
      const Eigen::Vector3d p_M = 1e-3 * m.vertices_mm[3 * t + c];
      EXPECT_LT((X_WO * m.X_OM * p_M - X_WO * p_O).norm(), 1e-12);
    }
}

TEST(BopModel, PlyAndModelsInfoRoundTrip) {
  const auto dir = testing::FreshDir("bop_model");
  const BopModel m = MakeBopModel(testing::PaperPrism());
  WritePly(dir / "obj_000001.ply", m);
  WriteModelsInfo(dir / "models_info.json", m);
  const testing::PlyMesh ply = testing::ReadAsciiPly(dir / "obj_000001.ply");
  ASSERT_EQ(ply.vertices.size(), 24u);
  ASSERT_EQ(ply.faces.size(), 8u);
  for (std::size_t i = 0; i < ply.vertices.size(); ++i) {
    EXPECT_NEAR((ply.vertices[i] - m.vertices_mm[i]).norm(), 0.0, 1e-5);
    EXPECT_NEAR(ply.normals[i].norm(), 1.0, 1e-5);
  }
  // Each face's winding agrees with its normal (outward, as the toolkit's renderer culls).
  for (const auto& f : ply.faces) {
    const Eigen::Vector3d a = ply.vertices[static_cast<std::size_t>(f[0])];
    const Eigen::Vector3d n = (ply.vertices[static_cast<std::size_t>(f[1])] - a)
                                  .cross(ply.vertices[static_cast<std::size_t>(f[2])] - a);
    EXPECT_GT(n.dot(ply.normals[static_cast<std::size_t>(f[0])]), 0.0);
    EXPECT_GT(n.dot(a), 0.0);  // outward from the box centre
  }
  const nlohmann::json info = testing::ReadJson(dir / "models_info.json");
  EXPECT_NEAR(info["1"]["size_y"].get<double>(), kLengthMm, 1e-9);
  EXPECT_NEAR(info["1"]["min_z"].get<double>(), -kHeightMm / 2, 1e-3);
  EXPECT_NEAR(info["1"]["diameter"].get<double>(), m.diameter_mm, 1e-9);
}

TEST(BopJson, LaidOutAsTheToolkitWritesIt) {
  const nlohmann::json v = {{"b", {1, 2.5, -0.125}}, {"a", nullptr}, {"c", {{"z", true}}}};
  EXPECT_EQ(PythonStyleJson(v), R"({"a": null, "b": [1, 2.5, -0.125], "c": {"z": true}})");
  const auto dir = testing::FreshDir("bop_json");
  WriteImageMap(dir / "m.json", {{10, {{"x", 1}}}, {2, {{"x", 2}}}});
  EXPECT_EQ(testing::ReadFile(dir / "m.json"), "{\n  \"2\": {\"x\": 2},\n  \"10\": {\"x\": 1}\n}");
  Eigen::Matrix3d R;
  R << 1, 2, 3, 4, 5, 6, 7, 8, 9;
  EXPECT_EQ(RowMajor(R).dump(), "[1.0,2.0,3.0,4.0,5.0,6.0,7.0,8.0,9.0]");
}

}  // namespace
}  // namespace vfg::dataset
