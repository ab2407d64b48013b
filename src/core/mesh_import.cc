#include "core/mesh_import.h"

#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <assimp/Importer.hpp>
#include <cctype>
#include <map>
#include <string>
#include <tuple>

#include "core/error.h"
#include "core/obj_file.h"

namespace vfg {

namespace {

// Why OBJ is read by vfgrasp's own reader and not by Assimp: Debian's Assimp is built in single
// precision (ai_real = float), which moves the prism's vertices by up to 6e-8 relative, and its OBJ
// importer emits one vertex per face corner in face order, which loses the file's vertex order;
// both change the physics' convex hull and so the shipped runs.
bool IsObj(const std::filesystem::path& file) {
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".obj";
}

[[noreturn]] void Fail(const std::filesystem::path& file, const std::string& why) {
  throw Error(fmt::format("{}: {}", file.string(), why));
}

void CheckReadable(const std::filesystem::path& file) {
  std::error_code ec;
  const auto status = std::filesystem::status(file, ec);
  if (ec || !std::filesystem::exists(status)) Fail(file, "mesh file does not exist");
  if (!std::filesystem::is_regular_file(status)) Fail(file, "mesh file is not a regular file");
}

// Every material's diffuse and base-colour textures must exist (embedded ones, "*N", do).
void CheckTextures(const std::filesystem::path& file, const aiScene& scene) {
  for (unsigned m = 0; m < scene.mNumMaterials; ++m) {
    const aiMaterial& material = *scene.mMaterials[m];
    for (const aiTextureType type : {aiTextureType_DIFFUSE, aiTextureType_BASE_COLOR}) {
      for (unsigned i = 0; i < material.GetTextureCount(type); ++i) {
        aiString path;
        if (material.GetTexture(type, i, &path) != aiReturn_SUCCESS) continue;
        const std::string name = path.C_Str();
        if (name.empty() || name[0] == '*' || scene.GetEmbeddedTexture(path.C_Str())) continue;
        if (!std::filesystem::is_regular_file(file.parent_path() / name))
          Fail(file, fmt::format("material '{}' names texture '{}', which does not exist",
                                 material.GetName().C_Str(), name));
      }
    }
  }
}

// Merges bitwise-equal positions, numbering them in order of first appearance.
class VertexMerger {
 public:
  explicit VertexMerger(MeshGeometry& out) : out_(out) {}
  int Add(const Eigen::Vector3d& p) {
    const auto [it, inserted] =
        index_.try_emplace(std::tuple(p.x(), p.y(), p.z()), static_cast<int>(out_.vertices.size()));
    if (inserted) out_.vertices.push_back(p);
    return it->second;
  }

 private:
  MeshGeometry& out_;
  std::map<std::tuple<double, double, double>, int> index_;
};

Eigen::Matrix4d ToEigen(const aiMatrix4x4& m) {
  Eigen::Matrix4d e;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) e(r, c) = static_cast<double>(m[r][c]);
  return e;
}

// Appends the triangles of every mesh under `node`, placed by the node transforms down to it.
void CollectNode(const aiScene& scene, const aiNode& node, const Eigen::Matrix4d& X_parent,
                 VertexMerger& merger, MeshGeometry& out) {
  const Eigen::Matrix4d X = X_parent * ToEigen(node.mTransformation);
  for (unsigned k = 0; k < node.mNumMeshes; ++k) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[k]];
    std::vector<int> index(mesh.mNumVertices, -1);
    const auto vertex = [&](unsigned i) {
      if (index[i] < 0) {
        const aiVector3D& v = mesh.mVertices[i];
        const Eigen::Vector4d p = X * Eigen::Vector4d(v.x, v.y, v.z, 1.0);
        index[i] = merger.Add(p.head<3>());
      }
      return index[i];
    };
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines
      out.triangles.push_back(
          {vertex(face.mIndices[0]), vertex(face.mIndices[1]), vertex(face.mIndices[2])});
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c)
    CollectNode(scene, *node.mChildren[c], X, merger, out);
}

const aiScene* ReadWithAssimp(const std::filesystem::path& file, Assimp::Importer& importer) {
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE,
                              aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const aiScene* scene =
      importer.ReadFile(file.string(), aiProcess_Triangulate | aiProcess_SortByPType |
                                           aiProcess_ValidateDataStructure);
  if (scene == nullptr)
    Fail(file, fmt::format("cannot read this mesh (Assimp: {})", importer.GetErrorString()));
  if ((scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) != 0 || scene->mRootNode == nullptr)
    Fail(file, "the file holds no complete mesh (Assimp read it as incomplete)");
  std::size_t triangles = 0;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) triangles += scene->mMeshes[m]->mNumFaces;
  if (triangles > kMaxMeshTriangles)
    Fail(file, fmt::format("{} triangles, more than the {} a mesh file may have", triangles,
                           kMaxMeshTriangles));
  return scene;
}

MeshGeometry ImportWithAssimp(const std::filesystem::path& file) {
  Assimp::Importer importer;
  const aiScene& scene = *ReadWithAssimp(file, importer);
  CheckTextures(file, scene);
  MeshGeometry out;
  VertexMerger merger(out);
  CollectNode(scene, *scene.mRootNode, Eigen::Matrix4d::Identity(), merger, out);
  return out;
}

MeshGeometry ImportObj(const std::filesystem::path& file) {
  ObjGeometry obj = ReadObjFile(file, kMaxMeshTriangles);
  for (const std::string& library : obj.material_libraries)
    if (!std::filesystem::is_regular_file(file.parent_path() / library))
      Fail(file, fmt::format("material library '{}' does not exist", library));
  if (!obj.material_libraries.empty()) {
    Assimp::Importer importer;  // the materials only: Assimp reads the MTL files
    CheckTextures(file, *ReadWithAssimp(file, importer));
  }
  return MeshGeometry{std::move(obj.vertices), std::move(obj.triangles)};
}

}  // namespace

MeshGeometry ImportMesh(const std::filesystem::path& file, const MeshImportOptions& options) {
  const Eigen::Vector3d& s = options.scale;
  if (!s.allFinite() || (s.array() <= 0.0).any())
    Fail(file, fmt::format("mesh scale ({}, {}, {}) must be finite and > 0", s.x(), s.y(), s.z()));
  CheckReadable(file);
  MeshGeometry mesh = IsObj(file) ? ImportObj(file) : ImportWithAssimp(file);
  if (mesh.triangles.empty()) Fail(file, "mesh has no triangles");
  if (s != Eigen::Vector3d::Ones())
    for (Eigen::Vector3d& v : mesh.vertices) v = v.cwiseProduct(s);
  return mesh;
}

double LengthUnitScale(std::string_view unit) {
  if (unit == "m") return 1.0;
  if (unit == "cm") return 0.01;
  if (unit == "mm") return 0.001;
  if (unit == "in") return 0.0254;
  throw Error(fmt::format("unknown length unit '{}' (one of {})", unit, LengthUnitNames()));
}

const char* LengthUnitNames() { return "m, cm, mm, in"; }

}  // namespace vfg
