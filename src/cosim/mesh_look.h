#pragma once
// A mesh with the look its file gives (core/mesh_import.h's MeshAppearance) as renderer shapes:
// one part per material, with its colour, texture coordinates and diffuse map.

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include "camera/render/scene.h"
#include "model/mesh.h"

namespace vfg::cosim {

/// Diffuse maps read so far, by file, so that shapes sharing one share it (and the renderer
/// uploads it once).
using TextureCache = std::map<std::filesystem::path, std::shared_ptr<const cam::Texture>>;

/// A triangle mesh (a URDF visual, the object) as the renderer's flat-shaded mesh.
std::shared_ptr<const cam::Mesh> RenderMesh(const model::TriangleMesh& mesh);

/// The triangles of a mesh that share one material, ready to draw.
struct MeshPart {
  std::shared_ptr<const cam::Mesh> mesh;  ///< flat-shaded, with texture coordinates if any
  std::shared_ptr<const cam::Texture> diffuse_map;  ///< null: none
  /// The material's diffuse colour; white under a diffuse map without one; absent: the caller's
  /// colour (a URDF <material>) applies.
  std::optional<Eigen::Vector3f> rgb;
};

/// `mesh`'s parts: one per material its triangles use, in the order of the mesh's materials,
/// then one for the triangles without a material (a mesh without materials is one part, the same
/// render mesh as RenderMesh's). Throws vfg::Error "FILE: reason" for a texture file that is not
/// an image.
std::vector<MeshPart> MeshParts(const model::TriangleMesh& mesh, TextureCache* textures);

/// The shapes that draw `parts`: `base` with each part's colour where it has one, poses the
/// identity, ids `instance_id`.
std::vector<cam::SceneShape> PartShapes(const std::vector<MeshPart>& parts,
                                        const cam::Material& base, std::uint16_t instance_id);

}  // namespace vfg::cosim
