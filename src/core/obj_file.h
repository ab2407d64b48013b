#pragma once
// Reading Wavefront OBJ files: vertex positions, texture coordinates and faces (polygons fanned
// into triangles) with their materials' names, in double precision and the file's order. Used only
// by core/mesh_import.h (see there why OBJ does not go through Assimp).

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
  std::vector<Eigen::Vector2d> texcoords;       ///< `vt` (u, v), in the file's order
  /// 0-based `vt` index of each triangle's corners (-1: the corner has none), parallel to
  /// `triangles`.
  std::vector<std::array<int, 3>> triangle_texcoords;
  std::vector<std::string> material_names;  ///< the `usemtl` names, in order of first use
  /// Index into `material_names` of each triangle (-1: before any `usemtl`).
  std::vector<int> triangle_materials;
  std::vector<int> triangle_lines;  ///< the line of each triangle's `f` record
};

/// Reads `v`, `vt` and `f` records ("i", "i/t", "i//n", "i/t/n"; negative indices are relative),
/// `usemtl` and the names of `mtllib` records; everything else is ignored. Throws vfg::Error
/// naming the file and line of malformed input, if there are no faces or more than
/// `max_triangles`.
ObjGeometry ReadObjFile(const std::filesystem::path& file, std::size_t max_triangles);

}  // namespace vfg
