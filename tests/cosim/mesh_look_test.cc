// A mesh file's look as renderer shapes: a material's Kd colour renders as that colour times the
// shading the same surface gets in white; a shipped textured object gets its map; a texture file
// that is no image is a clear error.

#include "cosim/mesh_look.h"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>

#include "camera/render/renderer.h"
#include "core/error.h"
#include "support/temp_dirs.h"

namespace vfg::cosim {
namespace {

std::filesystem::path Write(const std::filesystem::path& file, const std::string& text) {
  std::ofstream(file, std::ios::binary) << text;
  return file;
}

// A 0.2 m square in z = 0 facing -z, with a material library line `mtllib` (may be empty).
std::string Square(const std::string& mtllib) {
  return mtllib +
         "v -0.1 -0.1 0\nv -0.1 0.1 0\nv 0.1 0.1 0\nv 0.1 -0.1 0\nvt 0 0\nvt 0 1\nvt 1 1\nvt 1 0\n"
         "usemtl paint\nf 1/1 2/2 3/3 4/4\n";
}

class MeshLook : public ::testing::Test {
 protected:
  void SetUp() override {
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
  }
  void TearDown() override { std::filesystem::remove_all(dir); }
  // The shapes of `obj`, rendered from 0.5 m in front, lit by the key light only (from the
  // camera's side, obliquely: ambient plus part of the diffuse term).
  cv::Mat Render(const std::filesystem::path& obj, const cam::Material& base) {
    TextureCache textures;
    std::vector<cam::SceneShape> shapes =
        PartShapes(MeshParts(model::LoadObj(obj), &textures), base, 1);
    cam::Scene scene;
    scene.light.direction = Eigen::Vector3d(0.3, -0.2, 1.0);  // from the camera's side, oblique
    for (cam::SceneShape& s : shapes) {
      s.X_WS.translation() = Eigen::Vector3d(0.0, 0.0, 0.5);
      scene.shapes.push_back(s);
    }
    return renderer.Render(scene, Eigen::Isometry3d::Identity(), cam::RenderOutputs::kRgb).rgb;
  }
  std::filesystem::path dir = testing::TempPath(fmt::format("vfgrasp_mesh_look_{}", ::getpid()));
  cam::Renderer renderer{[] {
    cam::CameraConfig c;
    c.name = "test";
    c.intrinsics.width = 160;
    c.intrinsics.height = 120;
    c.intrinsics.fx = c.intrinsics.fy = 150.0;
    c.intrinsics.cx = 79.5;
    c.intrinsics.cy = 59.5;
    return c;
  }()};
};

TEST_F(MeshLook, AKdColourRendersAsItsShareOfTheWhiteSurfacesShade) {
  Write(dir / "paint.mtl", "newmtl paint\nKd 0.2 0.5 0.8\n");
  const auto painted = Write(dir / "painted.obj", Square("mtllib paint.mtl\n"));
  const auto bare = Write(dir / "bare.obj", Square(""));  // no library: the base colour
  const cam::Material white{Eigen::Vector3f::Ones(), 0.35f, 0.65f, 0.0f, 32.0f};
  const cv::Mat kd = Render(painted, white), shade = Render(bare, white);
  const cv::Vec3b p = kd.at<cv::Vec3b>(60, 80), s = shade.at<cv::Vec3b>(60, 80);
  ASSERT_GT(s[0], 100);                // the square is there and lit
  EXPECT_NEAR(p[2], 0.2 * s[2], 1.0);  // red
  EXPECT_NEAR(p[1], 0.5 * s[1], 1.0);  // green
  EXPECT_NEAR(p[0], 0.8 * s[0], 1.0);  // blue
  // A material without Kd or map takes the base colour.
  Write(dir / "plain.mtl", "newmtl paint\nNs 10\n");
  const auto plain = Write(dir / "plain.obj", Square("mtllib plain.mtl\n"));
  EXPECT_EQ(cv::norm(Render(plain, white), shade, cv::NORM_INF), 0.0);
}

TEST_F(MeshLook, TheShippedBoxGetsItsMap) {
  TextureCache textures;
  const std::filesystem::path box =
      std::filesystem::path(VFGRASP_SOURCE_ROOT) / "assets/objects/box/box.obj";
  const std::vector<MeshPart> parts = MeshParts(model::LoadObj(box), &textures);
  ASSERT_EQ(parts.size(), 1u);
  ASSERT_NE(parts[0].diffuse_map, nullptr);
  EXPECT_EQ(parts[0].rgb, Eigen::Vector3f::Ones());  // Kd 1 1 1
  EXPECT_EQ(parts[0].mesh->uvs.size(), parts[0].mesh->positions.size());
  EXPECT_EQ(parts[0].diffuse_map->bgr.cols, 512);
  // A mesh without materials is one part that takes the caller's colour.
  const std::vector<MeshPart> prism = MeshParts(
      model::LoadObj(std::filesystem::path(VFGRASP_SOURCE_ROOT) / "assets/prism.obj"), &textures);
  ASSERT_EQ(prism.size(), 1u);
  EXPECT_FALSE(prism[0].rgb.has_value());
  EXPECT_EQ(prism[0].diffuse_map, nullptr);
}

TEST_F(MeshLook, ATextureThatIsNoImageIsAClearError) {
  Write(dir / "t.png", "not a png");
  Write(dir / "t.mtl", "newmtl paint\nmap_Kd t.png\n");
  const auto obj = Write(dir / "t.obj", Square("mtllib t.mtl\n"));
  TextureCache textures;
  try {
    MeshParts(model::LoadObj(obj), &textures);
    ADD_FAILURE() << "no error";
  } catch (const vfg::Error& e) {
    EXPECT_EQ(
        std::string(e.what()).rfind((dir / "t.png").string() + ": cannot be read as an image", 0),
        0u)
        << e.what();
  }
}

}  // namespace
}  // namespace vfg::cosim
