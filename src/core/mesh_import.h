#pragma once
// Triangle meshes from files: Wavefront OBJ through vfgrasp's own reader (core/obj_file.h), every
// other format Assimp reads (STL, PLY, glTF/GLB, COLLADA, ...) through Assimp, scaled to metres.
// The one place a mesh file is opened (the object model, URDF <mesh> elements, the renderer).

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/mtl_file.h"

namespace vfg {

/// The most triangles a mesh file may hold; more is refused (a 1e6-triangle mesh takes ~100 MB).
inline constexpr std::size_t kMaxMeshTriangles = 1'000'000;

/// What a mesh file says about the look of its triangles; each per-triangle list is parallel to
/// MeshGeometry::triangles, or empty.
struct MeshAppearance {
  /// Texture coordinates of each triangle's corners, (0, 0) the image's lower-left corner and
  /// (1, 1) its upper-right (OBJ's `vt`, Assimp's channel 0); empty: the file has none.
  std::vector<std::array<Eigen::Vector2d, 3>> uvs;
  std::vector<MeshMaterial> materials;  ///< the materials the triangles use
  /// Index into `materials` of each triangle, -1 for none; empty: no triangle has a material.
  std::vector<int> triangle_materials;
};

/// An indexed triangle mesh as read: vertices in metres (after the scale), triangles 0-based in
/// the file's winding and order, and their materials and texture coordinates.
struct MeshGeometry {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> triangles;
  MeshAppearance appearance;
};

struct MeshImportOptions {
  /// Multiplies each coordinate (x, y, z) after reading; every entry must be > 0. URDF's <mesh
  /// scale> or LengthUnitScale(unit) of a file in other units.
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();
  /// Reads OBJ files with Assimp too (a second reader for tests; see mesh_import.cc for why OBJ
  /// is read by vfgrasp's own reader).
  bool obj_through_assimp = false;
};

/// Reads a mesh file. OBJ keeps the file's vertex order and double precision; other formats are
/// Assimp's (single precision), their per-corner vertices merged where bitwise equal, in order of
/// first appearance, every mesh of the file placed by its node transform. Materials: OBJ's MTL
/// libraries (core/mtl_file.h), Assimp's diffuse colour and texture (glTF's base colour; Assimp's
/// "DefaultMaterial" of files without one and embedded textures are not materials). Throws
/// vfg::Error "FILE: reason" (an MTL file's "FILE:LINE: reason") for a missing file, a format
/// Assimp cannot read, no triangles, more than kMaxMeshTriangles, a scale <= 0, a missing material
/// library, material or texture file, a textured triangle without texture coordinates.
MeshGeometry ImportMesh(const std::filesystem::path& file, const MeshImportOptions& options = {});

/// Metres per unit of a length unit name: "m", "cm", "mm", "in". Throws vfg::Error otherwise.
double LengthUnitScale(std::string_view unit);

/// The unit names LengthUnitScale takes, for help texts ("m, cm, mm, in").
const char* LengthUnitNames();

}  // namespace vfg
