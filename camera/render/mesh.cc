#include "camera/render/mesh.h"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "core/error.h"
#include "core/mesh_import.h"

namespace vfg::cam {

void Mesh::Validate() const {
  if (normals.size() != positions.size())
    throw vfg::Error(
        fmt::format("mesh has {} positions but {} normals", positions.size(), normals.size()));
  if (indices.size() % 3 != 0)
    throw vfg::Error(fmt::format("mesh index count {} is not a multiple of 3", indices.size()));
  for (std::size_t i = 0; i < positions.size(); ++i) {
    if (!positions[i].allFinite() || !normals[i].allFinite())
      throw vfg::Error(fmt::format("mesh vertex {} is not finite", i));
  }
  for (std::uint32_t index : indices) {
    if (index >= positions.size())
      throw vfg::Error(
          fmt::format("mesh index {} is out of range ({} vertices)", index, positions.size()));
  }
}

Mesh FlatShadedMesh(const std::vector<Eigen::Vector3d>& positions,
                    const std::vector<std::array<int, 3>>& triangles) {
  Mesh mesh;
  mesh.positions.reserve(3 * triangles.size());
  mesh.normals.reserve(3 * triangles.size());
  mesh.indices.reserve(3 * triangles.size());
  for (const auto& t : triangles) {
    for (int i : t) {
      if (i < 0 || static_cast<std::size_t>(i) >= positions.size())
        throw vfg::Error(
            fmt::format("triangle index {} is out of range ({} vertices)", i, positions.size()));
    }
    // Face normal in double so that thin triangles of large meshes keep their direction.
    const auto at = [&](int i) -> const Eigen::Vector3d& {
      return positions[static_cast<std::size_t>(i)];
    };
    const Eigen::Vector3d n = (at(t[1]) - at(t[0])).cross(at(t[2]) - at(t[0]));
    if (n.norm() < 1e-14) continue;
    const Eigen::Vector3f n_S = n.normalized().cast<float>();
    for (int i : t) {
      mesh.indices.push_back(static_cast<std::uint32_t>(mesh.positions.size()));
      mesh.positions.push_back(at(i).cast<float>());
      mesh.normals.push_back(n_S);
    }
  }
  return mesh;
}

Mesh LoadObjMesh(const std::filesystem::path& file) {
  const vfg::MeshGeometry obj = vfg::ImportMesh(file);
  return FlatShadedMesh(obj.vertices, obj.triangles);
}

Mesh UnitBoxMesh() {
  // Six faces, four vertices each, so that every face keeps its own normal.
  Mesh mesh;
  for (int axis = 0; axis < 3; ++axis) {
    for (float sign : {-1.0f, 1.0f}) {
      Eigen::Vector3f n = Eigen::Vector3f::Zero();
      n[axis] = sign;
      // In-face axes a, b with a x b = n so that (-a-b, a-b, a+b, -a+b) is CCW around n.
      Eigen::Vector3f a = Eigen::Vector3f::Zero();
      a[(axis + 1) % 3] = 1.0f;
      const Eigen::Vector3f b = n.cross(a);
      const auto base = static_cast<std::uint32_t>(mesh.positions.size());
      for (const auto& [sa, sb] : {std::pair{-1.0f, -1.0f}, std::pair{1.0f, -1.0f},
                                   std::pair{1.0f, 1.0f}, std::pair{-1.0f, 1.0f}}) {
        mesh.positions.push_back(n + sa * a + sb * b);
        mesh.normals.push_back(n);
      }
      for (std::uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) mesh.indices.push_back(base + i);
    }
  }
  return mesh;
}

Mesh UnitSphereMesh(int slices, int stacks) {
  if (slices < 3 || stacks < 2)
    throw vfg::Error(fmt::format(
        "sphere tessellation needs slices >= 3 and stacks >= 2, got {} x {}", slices, stacks));
  // Latitude rings from the south pole (k = 0) to the north pole (k = stacks); the seam is
  // duplicated so that every ring has slices + 1 vertices.
  Mesh mesh;
  for (int k = 0; k <= stacks; ++k) {
    const double theta = M_PI * k / stacks - M_PI / 2;
    for (int j = 0; j <= slices; ++j) {
      const double phi = 2.0 * M_PI * j / slices;
      const Eigen::Vector3f p(static_cast<float>(std::cos(theta) * std::cos(phi)),
                              static_cast<float>(std::cos(theta) * std::sin(phi)),
                              static_cast<float>(std::sin(theta)));
      mesh.positions.push_back(p);
      mesh.normals.push_back(p);
    }
  }
  const auto ring = static_cast<std::uint32_t>(slices + 1);
  for (int k = 0; k < stacks; ++k) {
    for (int j = 0; j < slices; ++j) {
      const std::uint32_t a = static_cast<std::uint32_t>(k) * ring + static_cast<std::uint32_t>(j);
      const std::uint32_t b = a + 1, c = a + ring + 1, d = a + ring;
      // Skip the zero-area triangle of each pole quad.
      if (k != 0) mesh.indices.insert(mesh.indices.end(), {a, b, c});
      if (k != stacks - 1) mesh.indices.insert(mesh.indices.end(), {a, c, d});
    }
  }
  return mesh;
}

double UnitSphereFacetError(int slices, int stacks) {
  // An equatorial quad is split along its diagonal; the diagonal's midpoint is the deepest point.
  return 1.0 - std::cos(std::hypot(M_PI / slices, M_PI / (2.0 * stacks)));
}

double UnitCylinderFacetError(int slices) { return 1.0 - std::cos(M_PI / slices); }

Mesh UnitCylinderMesh(int slices) {
  if (slices < 3)
    throw vfg::Error(fmt::format("cylinder tessellation needs slices >= 3, got {}", slices));
  Mesh mesh;
  // Side: two rings with radial normals (seam duplicated).
  for (int j = 0; j <= slices; ++j) {
    const double phi = 2.0 * M_PI * j / slices;
    const Eigen::Vector3f radial(static_cast<float>(std::cos(phi)),
                                 static_cast<float>(std::sin(phi)), 0.0f);
    for (float z : {-0.5f, 0.5f}) {
      mesh.positions.push_back(radial + Eigen::Vector3f(0, 0, z));
      mesh.normals.push_back(radial);
    }
  }
  for (int j = 0; j < slices; ++j) {
    const auto a = static_cast<std::uint32_t>(2 * j);  // bottom of column j; a + 1 is its top
    mesh.indices.insert(mesh.indices.end(), {a, a + 2, a + 3, a, a + 3, a + 1});
  }
  // Caps: a centre vertex and a ring each, with axial normals.
  for (float side : {-1.0f, 1.0f}) {
    const Eigen::Vector3f n(0, 0, side);
    const auto centre = static_cast<std::uint32_t>(mesh.positions.size());
    mesh.positions.push_back(0.5f * n);
    mesh.normals.push_back(n);
    for (int j = 0; j < slices; ++j) {
      const double phi = 2.0 * M_PI * j / slices;
      mesh.positions.emplace_back(static_cast<float>(std::cos(phi)),
                                  static_cast<float>(std::sin(phi)), 0.5f * side);
      mesh.normals.push_back(n);
    }
    for (int j = 0; j < slices; ++j) {
      const std::uint32_t a = centre + 1 + static_cast<std::uint32_t>(j);
      const std::uint32_t b = centre + 1 + static_cast<std::uint32_t>((j + 1) % slices);
      // CCW seen from outside: increasing phi on the top cap, decreasing on the bottom one.
      if (side > 0)
        mesh.indices.insert(mesh.indices.end(), {centre, a, b});
      else
        mesh.indices.insert(mesh.indices.end(), {centre, b, a});
    }
  }
  return mesh;
}

}  // namespace vfg::cam
