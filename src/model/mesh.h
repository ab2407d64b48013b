#pragma once
// Triangle meshes read from Wavefront OBJ files (positions and faces only).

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

/// Reads an OBJ file with vfg::ReadObjFile (core/obj_file.h). Throws vfg::Error naming the file
/// and line on malformed input.
TriangleMesh LoadObj(const std::filesystem::path& file);

}  // namespace vfg::model
