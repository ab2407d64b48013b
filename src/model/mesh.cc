#include "model/mesh.h"

#include "core/mesh_import.h"

namespace vfg::model {

Eigen::Vector3d TriangleMesh::TriangleNormal(int t) const {
  const auto& tri = triangles[t];
  const Eigen::Vector3d& a = vertices[tri[0]];
  return (vertices[tri[1]] - a).cross(vertices[tri[2]] - a).normalized();
}

TriangleMesh LoadObj(const std::filesystem::path& file) {
  MeshGeometry mesh = ImportMesh(file);
  return TriangleMesh{std::move(mesh.vertices), std::move(mesh.triangles)};
}

}  // namespace vfg::model
