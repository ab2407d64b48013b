#pragma once
// Reading Wavefront MTL material libraries: each `newmtl` with its diffuse colour (`Kd`) and
// diffuse texture (`map_Kd`, resolved against the MTL file's folder). Used only by
// core/mesh_import.h for OBJ files.

#include <Eigen/Core>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace vfg {

/// A surface material of a mesh file (an MTL `newmtl`, an Assimp material).
struct MeshMaterial {
  std::string name;
  /// The diffuse colour (R, G, B in [0, 1]; MTL `Kd`); it multiplies the texture where there is
  /// one. Absent: white under a texture, else the colour the caller gives (a URDF <material>).
  std::optional<Eigen::Vector3d> diffuse_rgb;
  /// The diffuse texture image (MTL `map_Kd`, resolved against the MTL file's folder; Assimp's
  /// against the mesh file's), absolute; empty: none. It exists (checked on reading).
  std::filesystem::path diffuse_texture;
};

/// Reads `newmtl NAME`, `Kd r g b` (each in [0, 1]) and `map_Kd FILE` (the rest of the line, so a
/// name may hold spaces; options such as `-s` are refused); everything else is ignored. Throws
/// vfg::Error "MTL:LINE: reason" for a malformed record, a texture file that does not exist (its
/// name as written and the path looked at) or a record before the first `newmtl`.
std::vector<MeshMaterial> ReadMtlFile(const std::filesystem::path& file);

}  // namespace vfg
