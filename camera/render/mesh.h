#pragma once
// Triangle meshes for the renderer: the mesh type, flat shading, mesh files (core/mesh_import.h)
// and the unit primitives (box, sphere, cylinder) that scene shapes are scaled from.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <filesystem>
#include <vector>

namespace vfg::cam {

/// An indexed triangle mesh in its own frame (the shape frame S). Immutable once shared with a
/// scene: the renderer uploads it once and recognises it by identity afterwards.
struct Mesh {
  /// Vertex positions in the shape frame [m].
  std::vector<Eigen::Vector3f> positions;
  /// Unit vertex normals in the shape frame, one per position.
  std::vector<Eigen::Vector3f> normals;
  /// Three indices per triangle, counter-clockwise seen from outside (outward normal).
  std::vector<std::uint32_t> indices;

  int TriangleCount() const { return static_cast<int>(indices.size() / 3); }
  /// Throws vfg::Error if sizes disagree, an index is out of range or a value is not finite.
  void Validate() const;
};

/// Flat-shaded mesh from shared positions and triangles (CCW from outside), as OBJ files and
/// URDF meshes hold them: vertices are duplicated per triangle so that each face gets its own
/// normal. Degenerate triangles are dropped.
Mesh FlatShadedMesh(const std::vector<Eigen::Vector3d>& positions,
                    const std::vector<std::array<int, 3>>& triangles);

/// Reads a mesh file with vfg::ImportMesh (OBJ, STL, PLY, glTF/GLB, COLLADA; the name is from when
/// only OBJ was read) and returns it flat-shaded, in the file's units. Throws vfg::Error
/// "FILE: reason" for anything it cannot use.
Mesh LoadObjMesh(const std::filesystem::path& file);

/// Box with half-extents 1 (from -1 to +1 on each axis), flat faces.
Mesh UnitBoxMesh();

/// Sphere of radius 1 centred on the origin with `slices` around z and `stacks` from pole to pole.
/// Vertices lie on the sphere and facets inside it (see UnitSphereFacetError).
Mesh UnitSphereMesh(int slices, int stacks);

/// Largest inward distance of UnitSphereMesh's facets from the unit sphere:
/// 1 - cos(hypot(pi / slices, pi / (2 stacks))), reached at the centre of an equatorial facet.
double UnitSphereFacetError(int slices, int stacks);

/// Cylinder of radius 1 along z from -0.5 to +0.5 with flat caps and `slices` side facets
/// (smooth side normals). Side facets are inside the cylinder (see UnitCylinderFacetError).
Mesh UnitCylinderMesh(int slices);

/// Largest inward distance of UnitCylinderMesh's side facets from the unit cylinder:
/// 1 - cos(pi / slices).
double UnitCylinderFacetError(int slices);

}  // namespace vfg::cam
