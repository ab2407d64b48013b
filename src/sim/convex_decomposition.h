#pragma once
// The object's collision geometry: a convex mesh is its own hull (one piece); a non-convex mesh
// is split into convex pieces by HACD (Bullet's extras, Debian libbullet-extras-dev), each piece
// the convex hull of a cluster of the mesh's triangles. HACD stays behind this header.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "model/mesh.h"

namespace vfg::sim {

/// HACD's parameters (they are part of the cache key: another value is another decomposition).
struct DecompositionParams {
  double concavity = 0.002;        ///< allowed concavity per piece, fraction of the mesh's size
  int min_pieces = 1;              ///< HACD stops merging clusters at this many
  int max_vertices_per_hull = 64;  ///< vertices of each piece's hull at most
};

/// One convex piece: the points whose convex hull it is, in the mesh frame [m].
struct ConvexPiece {
  std::vector<Eigen::Vector3d> points;
};

/// A mesh's collision geometry and how well it fits the mesh.
struct ObjectCollision {
  bool convex = true;               ///< the mesh is convex: one piece, the mesh's own vertices
  std::vector<ConvexPiece> pieces;  ///< in HACD's order (deterministic for a given mesh)
  double mesh_volume = 0.0;         ///< [m^3]
  double hull_volume = 0.0;         ///< sum of the pieces' hull volumes [m^3]
  /// hull_volume / mesh_volume: 1 for a convex mesh; above 1 where pieces bridge a concavity.
  double VolumeRatio() const { return hull_volume / mesh_volume; }
};

/// True if every vertex lies on the inner side of every triangle's plane, within `tolerance`
/// times the mesh's bounding-box diagonal.
bool IsConvexMesh(const model::TriangleMesh& mesh, double tolerance = 1e-6);

/// Volume of the convex hull of `points` [m^3] (Bullet's hull computer).
double ConvexHullVolume(const std::vector<Eigen::Vector3d>& points);

/// The collision geometry of a closed, outward-wound mesh: one piece if IsConvexMesh, else
/// HACD's pieces. Throws vfg::Error if HACD fails. Deterministic.
ObjectCollision ComputeObjectCollision(const model::TriangleMesh& mesh,
                                       const DecompositionParams& params = {});

/// "convex: 1 piece, hull / mesh volume 1.000" or "non-convex: N pieces, ..." for reports.
std::string DescribeCollision(const ObjectCollision& collision);

}  // namespace vfg::sim
