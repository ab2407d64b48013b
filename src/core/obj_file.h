#pragma once
// Reading Wavefront OBJ files: vertex positions and faces (polygons fanned into triangles), in
// double precision and the file's order. Used only by core/mesh_import.h (see there why OBJ does
// not go through Assimp).

#include <Eigen/Core>
#include <array>
#include <filesystem>
#include <string>
#include <vector>

namespace vfg {

struct ObjGeometry {
  std::vector<Eigen::Vector3d> vertices;        ///< in the file's units
  std::vector<std::array<int, 3>> triangles;    ///< 0-based indices, in the file's winding
  std::vector<std::string> material_libraries;  ///< the `mtllib` names, as written
};

/// Reads `v` and `f` records ("i", "i/t", "i//n", "i/t/n"; negative indices are relative) and
/// the names of `mtllib` records; everything else is ignored. Throws vfg::Error naming the file
/// and line of malformed input, if there are no faces or more than `max_triangles`.
ObjGeometry ReadObjFile(const std::filesystem::path& file, std::size_t max_triangles);

}  // namespace vfg
