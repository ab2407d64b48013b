#include "core/mesh_import.h"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <sstream>
#include <string>

#include "core/error.h"
#include "core/obj_file.h"
#include "support/temp_dirs.h"

namespace vfg {
namespace {

const std::filesystem::path kPrism =
    std::filesystem::path(VFGRASP_SOURCE_ROOT) / "assets/prism.obj";

std::filesystem::path Dir() {
  const auto dir = testing::TempPath(fmt::format("vfgrasp_mesh_import_{}", ::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

std::filesystem::path Write(const std::filesystem::path& file, const std::string& text) {
  std::ofstream(file, std::ios::binary) << text;
  return file;
}

// A second, minimal reader of the prism's OBJ (its faces are triangles with plain indices).
MeshGeometry ParsePlainObj(const std::filesystem::path& file) {
  MeshGeometry m;
  std::ifstream in(file);
  std::string line, tag;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    if (!(s >> tag)) continue;
    if (tag == "v") {
      Eigen::Vector3d v;
      s >> v.x() >> v.y() >> v.z();
      m.vertices.push_back(v);
    } else if (tag == "f") {
      std::array<int, 3> t{};
      s >> t[0] >> t[1] >> t[2];
      m.triangles.push_back({t[0] - 1, t[1] - 1, t[2] - 1});
    }
  }
  return m;
}

// The prism's triangles as ASCII STL and as PLY, corners printed with 9 significant digits.
std::string PrismStl(const MeshGeometry& m) {
  std::string s = "solid prism\n";
  for (const auto& t : m.triangles) {
    s += " facet normal 0 0 0\n  outer loop\n";
    for (int i : t)
      s += fmt::format("   vertex {:.9g} {:.9g} {:.9g}\n", m.vertices[i].x(), m.vertices[i].y(),
                       m.vertices[i].z());
    s += "  endloop\n endfacet\n";
  }
  return s + "endsolid prism\n";
}

std::string PrismPly(const MeshGeometry& m) {
  std::string s = fmt::format(
      "ply\nformat ascii 1.0\nelement vertex {}\nproperty float x\nproperty float y\n"
      "property float z\nelement face {}\nproperty list uchar int vertex_indices\nend_header\n",
      m.vertices.size(), m.triangles.size());
  for (const auto& v : m.vertices) s += fmt::format("{:.9g} {:.9g} {:.9g}\n", v.x(), v.y(), v.z());
  for (const auto& t : m.triangles) s += fmt::format("3 {} {} {}\n", t[0], t[1], t[2]);
  return s;
}

// Same triangles, corner by corner, within single precision.
void ExpectSameTriangles(const MeshGeometry& a, const MeshGeometry& b, double tol) {
  ASSERT_EQ(a.triangles.size(), b.triangles.size());
  for (std::size_t t = 0; t < a.triangles.size(); ++t)
    for (int c = 0; c < 3; ++c)
      EXPECT_LT((a.vertices[a.triangles[t][c]] - b.vertices[b.triangles[t][c]]).norm(), tol)
          << "triangle " << t << " corner " << c;
}

TEST(MeshImport, ThePrismObjKeepsTheFilesVerticesAndTrianglesExactly) {
  const MeshGeometry expected = ParsePlainObj(kPrism);
  const MeshGeometry mesh = ImportMesh(kPrism);
  EXPECT_EQ(mesh.vertices, expected.vertices);  // bitwise, in the file's order
  EXPECT_EQ(mesh.triangles, expected.triangles);
}

TEST(MeshImport, StlAndPlyThroughAssimpGiveThePrismsTrianglesInOrder) {
  const auto dir = Dir();
  const MeshGeometry prism = ImportMesh(kPrism);
  for (const auto& file :
       {Write(dir / "prism.stl", PrismStl(prism)), Write(dir / "prism.ply", PrismPly(prism))}) {
    SCOPED_TRACE(file.string());
    const MeshGeometry mesh = ImportMesh(file);
    EXPECT_EQ(mesh.vertices.size(), 6u);  // per-corner vertices merged again
    ExpectSameTriangles(mesh, prism, 1e-7);
    // Debian's Assimp is single precision: why OBJ files keep vfgrasp's double reader.
    EXPECT_NE(mesh.vertices[0].x(), prism.vertices[0].x());
  }
}

// glTF with one node translated by (1, 2, 3): the node transform places the mesh.
TEST(MeshImport, GltfMeshesArePlacedByTheirNodes) {
  const auto dir = Dir();
  // Buffer: 3 float32 positions (0,0,0), (1,0,0), (0,1,0), base64 of 36 bytes.
  const std::string gltf = R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],
 "nodes":[{"mesh":0,"translation":[1,2,3]}],
 "meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],
 "accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3",
   "min":[0,0,0],"max":[1,1,0]}],
 "bufferViews":[{"buffer":0,"byteLength":36}],
 "buffers":[{"byteLength":36,"uri":"data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA"}]})";
  const MeshGeometry mesh = ImportMesh(Write(dir / "tri.gltf", gltf));
  ASSERT_EQ(mesh.triangles.size(), 1u);
  ASSERT_EQ(mesh.vertices.size(), 3u);
  EXPECT_EQ(mesh.vertices[mesh.triangles[0][1]], Eigen::Vector3d(2, 2, 3));
}

TEST(MeshImport, ScaleMultipliesEachAxisAndMustBePositive) {
  const MeshGeometry prism = ImportMesh(kPrism);
  const MeshGeometry scaled = ImportMesh(kPrism, {Eigen::Vector3d(2, 1, 0.001)});
  EXPECT_EQ(scaled.vertices[2], prism.vertices[2].cwiseProduct(Eigen::Vector3d(2, 1, 0.001)));
  for (const double bad : {0.0, -1.0}) {
    try {
      ImportMesh(kPrism, {Eigen::Vector3d(1, bad, 1)});
      ADD_FAILURE() << "no error";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("prism.obj: mesh scale"), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(LengthUnitScale("mm"), 0.001);
  EXPECT_THROW(LengthUnitScale("furlong"), Error);
}

// Each bad file gives "FILE: reason" with the reason's words.
void ExpectError(const std::filesystem::path& file, const std::string& words) {
  try {
    ImportMesh(file);
    ADD_FAILURE() << file << ": no error";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind(file.string() + ":", 0), 0u) << what;
    EXPECT_NE(what.find(words), std::string::npos) << what;
  }
}

TEST(MeshImport, BadFilesAreClearErrors) {
  const auto dir = Dir();
  ExpectError(dir / "missing.stl", "mesh file does not exist");
  ExpectError(dir, "not a regular file");
  ExpectError(Write(dir / "noise.stl", "this is not a mesh\n"), "cannot read this mesh");
  ExpectError(Write(dir / "noise.xyzzy", "v 0 0 0\n"), "cannot read this mesh");
  const std::string tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  ExpectError(Write(dir / "nolib.obj", "mtllib gone.mtl\n" + tri), "material library 'gone.mtl'");
  Write(dir / "tex.mtl", "newmtl wood\nKd 1 1 1\nmap_Kd wood.png\n");
  ExpectError(Write(dir / "tex.obj", "mtllib tex.mtl\nusemtl wood\n" + tri),
              "material 'wood' names texture 'wood.png', which does not exist");
  Write(dir / "wood.png", "");  // present (its content is the renderer's business)
  EXPECT_EQ(ImportMesh(dir / "tex.obj").triangles.size(), 1u);
}

TEST(MeshImport, MoreTrianglesThanTheLimitAreRefused) {
  const auto dir = Dir();
  const auto file = Write(dir / "quad.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n");
  EXPECT_EQ(ReadObjFile(file, 2).triangles.size(), 2u);
  try {
    ReadObjFile(file, 1);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("quad.obj:5: more than 1 triangles"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace vfg
