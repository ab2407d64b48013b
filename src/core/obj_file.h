#pragma once
// Reading Wavefront OBJ files: vertex positions and faces (polygons fanned into triangles).
// The one OBJ parser of the project (the model's meshes and the renderer's both use it).

#include <Eigen/Core>
#include <array>
#include <filesystem>
#include <vector>

namespace vfg {

struct ObjGeometry {
  std::vector<Eigen::Vector3d> vertices;      ///< in the file's units
  std::vector<std::array<int, 3>> triangles;  ///< 0-based indices, in the file's winding
};

/// Reads `v` and `f` records ("i", "i/t", "i//n", "i/t/n"; negative indices are relative);
/// everything else is ignored. Throws vfg::Error naming the file and line of malformed input,
/// or if there are no faces.
ObjGeometry ReadObjFile(const std::filesystem::path& file);

}  // namespace vfg
