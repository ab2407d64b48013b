#pragma once
// Triangle meshes read from mesh files through core/mesh_import.h (positions and faces).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <filesystem>
#include <vector>

namespace vfg::model {

/// An indexed triangle mesh in its own frame [m]; triangles wind counter-clockwise seen from
/// outside.
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> triangles;

  /// Outward unit normal of triangle t.
  Eigen::Vector3d TriangleNormal(int t) const;
};

/// Reads any mesh file vfg::ImportMesh reads (core/mesh_import.h; the name is from OBJ days).
/// Throws vfg::Error "FILE: reason" (with the line for OBJ).
TriangleMesh LoadObj(const std::filesystem::path& file);

}  // namespace vfg::model
