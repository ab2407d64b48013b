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
#include <optional>
#include <string>
#include <tuple>

#include "core/error.h"
#include "core/mtl_file.h"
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

// Assimp's material `m` as a mesh material; nullopt for Assimp's stand-in of files without one.
// Its diffuse (glTF: base-colour) texture must exist; embedded ones ("*N") are not read.
std::optional<MeshMaterial> MaterialOf(const std::filesystem::path& file, const aiMaterial& m) {
  MeshMaterial out;
  out.name = m.GetName().C_Str();
  aiColor4D base;
  aiColor3D diffuse;
  if (m.Get(AI_MATKEY_BASE_COLOR, base) == aiReturn_SUCCESS)
    out.diffuse_rgb = Eigen::Vector3d(base.r, base.g, base.b);
  else if (m.Get(AI_MATKEY_COLOR_DIFFUSE, diffuse) == aiReturn_SUCCESS)
    out.diffuse_rgb = Eigen::Vector3d(diffuse.r, diffuse.g, diffuse.b);
  for (const aiTextureType type : {aiTextureType_BASE_COLOR, aiTextureType_DIFFUSE}) {
    aiString path;
    if (m.GetTextureCount(type) == 0 || m.GetTexture(type, 0, &path) != aiReturn_SUCCESS) continue;
    const std::string name = path.C_Str();
    if (name.empty() || name[0] == '*') continue;
    const std::filesystem::path texture = file.parent_path() / name;
    if (!std::filesystem::is_regular_file(texture))
      Fail(file,
           fmt::format("material '{}' names texture '{}', which does not exist (looked for {})",
                       out.name, name, texture.string()));
    out.diffuse_texture = std::filesystem::absolute(texture);
    break;
  }
  if (out.name == AI_DEFAULT_MATERIAL_NAME && out.diffuse_texture.empty()) return std::nullopt;
  if (out.diffuse_rgb) *out.diffuse_rgb = out.diffuse_rgb->cwiseMax(0.0).cwiseMin(1.0);
  return out;
}

// Refuses a triangle whose material has a texture but which has no texture coordinates; the
// message names the triangle's line where `lines` (per triangle) is given, else its number.
void CheckTexturedTrianglesHaveUvs(const std::filesystem::path& file, const MeshAppearance& look,
                                   const std::vector<bool>& has_uvs,
                                   const std::vector<int>* lines = nullptr) {
  for (std::size_t t = 0; t < look.triangle_materials.size(); ++t) {
    const int m = look.triangle_materials[t];
    if (m < 0 || look.materials[static_cast<std::size_t>(m)].diffuse_texture.empty() || has_uvs[t])
      continue;
    const std::string where = lines ? fmt::format("{}:{}", file.string(), (*lines)[t])
                                    : fmt::format("{}: triangle {}", file.string(), t + 1);
    throw Error(
        fmt::format("{}: a face of material '{}' has no texture coordinates (vt), which "
                    "its texture needs",
                    where, look.materials[static_cast<std::size_t>(m)].name));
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

// What CollectNode gathers besides the geometry: Assimp's material index -> ours (-2 not yet
// converted, -1 none), and whether each triangle has texture coordinates.
struct AssimpLook {
  std::vector<int> material_index;
  std::vector<bool> has_uvs;
};

// Appends the material and texture coordinates of Assimp's triangle `face` of `mesh`.
void AddTriangleLook(const std::filesystem::path& file, const aiScene& scene, const aiMesh& mesh,
                     const aiFace& face, AssimpLook& look, MeshAppearance& out) {
  int& m = look.material_index[mesh.mMaterialIndex];
  if (m == -2) {
    const std::optional<MeshMaterial> material =
        MaterialOf(file, *scene.mMaterials[mesh.mMaterialIndex]);
    m = material ? static_cast<int>(out.materials.size()) : -1;
    if (material) out.materials.push_back(*material);
  }
  out.triangle_materials.push_back(m);
  std::array<Eigen::Vector2d, 3> uv;
  uv.fill(Eigen::Vector2d::Zero());
  if (mesh.HasTextureCoords(0))
    for (int c = 0; c < 3; ++c) {
      const aiVector3D& t = mesh.mTextureCoords[0][face.mIndices[c]];
      uv[static_cast<std::size_t>(c)] = Eigen::Vector2d(t.x, t.y);
    }
  out.uvs.push_back(uv);
  look.has_uvs.push_back(mesh.HasTextureCoords(0));
}

// Appends the triangles of every mesh under `node`, placed by the node transforms down to it.
void CollectNode(const std::filesystem::path& file, const aiScene& scene, const aiNode& node,
                 const Eigen::Matrix4d& X_parent, VertexMerger& merger, AssimpLook& look,
                 MeshGeometry& out) {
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
      AddTriangleLook(file, scene, mesh, face, look, out.appearance);
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c)
    CollectNode(file, scene, *node.mChildren[c], X, merger, look, out);
}

// Drops the per-triangle lists that say nothing: no material anywhere, no coordinates anywhere.
void DropEmptyLook(const std::vector<bool>& has_uvs, MeshAppearance& look) {
  if (std::none_of(has_uvs.begin(), has_uvs.end(), [](bool b) { return b; })) look.uvs.clear();
  if (look.materials.empty()) look.triangle_materials.clear();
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
  MeshGeometry out;
  VertexMerger merger(out);
  AssimpLook look{std::vector<int>(scene.mNumMaterials, -2), {}};
  CollectNode(file, scene, *scene.mRootNode, Eigen::Matrix4d::Identity(), merger, look, out);
  CheckTexturedTrianglesHaveUvs(file, out.appearance, look.has_uvs);
  DropEmptyLook(look.has_uvs, out.appearance);
  return out;
}

// The materials of an OBJ file's MTL libraries, by name (the first definition of a name wins).
std::map<std::string, MeshMaterial> ObjMaterials(const std::filesystem::path& file,
                                                 const ObjGeometry& obj) {
  std::map<std::string, MeshMaterial> by_name;
  for (const std::string& library : obj.material_libraries) {
    const std::filesystem::path mtl = file.parent_path() / library;
    if (!std::filesystem::is_regular_file(mtl))
      Fail(file, fmt::format("material library '{}' does not exist", library));
    for (MeshMaterial& m : ReadMtlFile(mtl)) by_name.try_emplace(m.name, std::move(m));
  }
  return by_name;
}

// The OBJ's materials and texture coordinates in MeshAppearance's form. `usemtl` names that no
// library defines are refused; without any `mtllib`, `usemtl` records are ignored.
MeshAppearance ObjAppearance(const std::filesystem::path& file, const ObjGeometry& obj) {
  MeshAppearance look;
  const std::map<std::string, MeshMaterial> by_name = ObjMaterials(file, obj);
  if (!obj.material_libraries.empty() && !obj.material_names.empty()) {
    for (const std::string& name : obj.material_names) {
      const auto it = by_name.find(name);
      if (it == by_name.end())
        Fail(file, fmt::format("usemtl '{}' is in none of its material libraries", name));
      look.materials.push_back(it->second);
    }
    look.triangle_materials = obj.triangle_materials;
  }
  std::vector<bool> has_uvs;
  for (const std::array<int, 3>& corners : obj.triangle_texcoords) {
    std::array<Eigen::Vector2d, 3> uv;
    uv.fill(Eigen::Vector2d::Zero());
    for (std::size_t c = 0; c < 3; ++c)
      if (corners[c] >= 0) uv[c] = obj.texcoords[static_cast<std::size_t>(corners[c])];
    look.uvs.push_back(uv);
    has_uvs.push_back(std::all_of(corners.begin(), corners.end(), [](int i) { return i >= 0; }));
  }
  CheckTexturedTrianglesHaveUvs(file, look, has_uvs, &obj.triangle_lines);
  if (obj.texcoords.empty()) look.uvs.clear();
  return look;
}

MeshGeometry ImportObj(const std::filesystem::path& file) {
  ObjGeometry obj = ReadObjFile(file, kMaxMeshTriangles);
  MeshAppearance look = ObjAppearance(file, obj);
  return MeshGeometry{std::move(obj.vertices), std::move(obj.triangles), std::move(look)};
}

}  // namespace

MeshGeometry ImportMesh(const std::filesystem::path& file, const MeshImportOptions& options) {
  const Eigen::Vector3d& s = options.scale;
  if (!s.allFinite() || (s.array() <= 0.0).any())
    Fail(file, fmt::format("mesh scale ({}, {}, {}) must be finite and > 0", s.x(), s.y(), s.z()));
  CheckReadable(file);
  MeshGeometry mesh =
      IsObj(file) && !options.obj_through_assimp ? ImportObj(file) : ImportWithAssimp(file);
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
