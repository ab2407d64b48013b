#pragma once
// Triangle meshes from files: Wavefront OBJ through vfgrasp's own reader (core/obj_file.h), every
// other format Assimp reads (STL, PLY, glTF/GLB, COLLADA, ...) through Assimp, scaled to metres.
// The one place a mesh file is opened (the object model, URDF <mesh> elements, the renderer).

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <filesystem>
#include <string_view>
#include <vector>

namespace vfg {

/// The most triangles a mesh file may hold; more is refused (a 1e6-triangle mesh takes ~100 MB).
inline constexpr std::size_t kMaxMeshTriangles = 1'000'000;

/// An indexed triangle mesh as read: vertices in metres (after the scale), triangles 0-based in
/// the file's winding and order.
struct MeshGeometry {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> triangles;
};

struct MeshImportOptions {
  /// Multiplies each coordinate (x, y, z) after reading; every entry must be > 0. URDF's <mesh
  /// scale> or LengthUnitScale(unit) of a file in other units.
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();
};

/// Reads a mesh file. OBJ keeps the file's vertex order and double precision; other formats are
/// Assimp's (single precision), their per-corner vertices merged where bitwise equal, in order of
/// first appearance, every mesh of the file placed by its node transform. Throws vfg::Error
/// "FILE: reason" for a missing file, a format Assimp cannot read, no triangles, more than
/// kMaxMeshTriangles, a scale <= 0, a missing material library or texture file.
MeshGeometry ImportMesh(const std::filesystem::path& file, const MeshImportOptions& options = {});

/// Metres per unit of a length unit name: "m", "cm", "mm", "in". Throws vfg::Error otherwise.
double LengthUnitScale(std::string_view unit);

/// The unit names LengthUnitScale takes, for help texts ("m, cm, mm, in").
const char* LengthUnitNames();

}  // namespace vfg
