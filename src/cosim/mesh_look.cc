#include "cosim/mesh_look.h"

#include <array>

#include "camera/render/mesh.h"

namespace vfg::cosim {
namespace {

// The triangles of `mesh` whose material index is `material` (-1: none), with their texture
// coordinates, as a flat-shaded render mesh.
std::shared_ptr<const cam::Mesh> SubMesh(const model::TriangleMesh& mesh, int material) {
  const MeshAppearance& look = mesh.appearance;
  std::vector<std::array<int, 3>> triangles;
  std::vector<std::array<Eigen::Vector2d, 3>> uvs;
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    if (look.triangle_materials[t] != material) continue;
    triangles.push_back(mesh.triangles[t]);
    if (!look.uvs.empty()) uvs.push_back(look.uvs[t]);
  }
  return std::make_shared<const cam::Mesh>(cam::FlatShadedMesh(mesh.vertices, triangles, uvs));
}

std::shared_ptr<const cam::Texture> TextureOf(const std::filesystem::path& file,
                                              TextureCache* textures) {
  std::shared_ptr<const cam::Texture>& texture = (*textures)[file];
  if (!texture) texture = cam::LoadTexture(file);
  return texture;
}

}  // namespace

std::shared_ptr<const cam::Mesh> RenderMesh(const model::TriangleMesh& mesh) {
  return std::make_shared<const cam::Mesh>(cam::FlatShadedMesh(mesh.vertices, mesh.triangles));
}

std::vector<MeshPart> MeshParts(const model::TriangleMesh& mesh, TextureCache* textures) {
  const MeshAppearance& look = mesh.appearance;
  if (look.triangle_materials.empty()) return {MeshPart{RenderMesh(mesh), nullptr, std::nullopt}};
  std::vector<MeshPart> parts;
  const int count = static_cast<int>(look.materials.size());
  for (int k = 0; k <= count; ++k) {
    const int material = k == count ? -1 : k;  // the triangles without a material last
    MeshPart part{SubMesh(mesh, material), nullptr, std::nullopt};
    if (part.mesh->indices.empty()) continue;
    if (material >= 0) {
      const MeshMaterial& m = look.materials[static_cast<std::size_t>(material)];
      if (!m.diffuse_texture.empty() && !part.mesh->uvs.empty())
        part.diffuse_map = TextureOf(m.diffuse_texture, textures);
      if (m.diffuse_rgb)
        part.rgb = m.diffuse_rgb->cast<float>();
      else if (part.diffuse_map)
        part.rgb = Eigen::Vector3f::Ones();
    }
    parts.push_back(std::move(part));
  }
  return parts;
}

std::vector<cam::SceneShape> PartShapes(const std::vector<MeshPart>& parts,
                                        const cam::Material& base, std::uint16_t instance_id) {
  std::vector<cam::SceneShape> shapes;
  for (const MeshPart& part : parts) {
    cam::SceneShape s =
        cam::SceneShape::MeshShape(part.mesh, Eigen::Isometry3d::Identity(), base, instance_id);
    if (part.rgb) s.material.rgb = *part.rgb;
    s.diffuse_map = part.diffuse_map;
    shapes.push_back(std::move(s));
  }
  return shapes;
}

}  // namespace vfg::cosim
