#pragma once
// The flat parts of a triangle mesh: edge-connected triangles that lie in one plane (within an
// angle and a distance), each with its outline in a 2D frame of its plane. Tags are placed on
// them (camera/tag_placement.h) and hand-written layouts are checked against them
// (camera/tag_surface_check.h).

#include <Eigen/Core>
#include <array>
#include <vector>

namespace vfg::cam {

/// A triangle mesh as the camera library takes it: the object's mesh in its body frame [m],
/// triangles counter-clockwise seen from outside (cosim copies the object model's mesh).
struct SurfaceMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> triangles;
};

/// How far a triangle may lean out of a region and still belong to it.
struct PlaneTolerance {
  /// Largest angle between a triangle's normal and the region's first triangle's [deg] (a
  /// 64-facet cylinder's neighbouring facets differ by 5.6 deg, and stay apart).
  double angle_deg = 0.5;
  /// Largest distance of a triangle's vertices from that triangle's plane [m].
  double distance_m = 1e-5;
};

using Segment2d = std::array<Eigen::Vector2d, 2>;
using Triangle2d = std::array<Eigen::Vector2d, 3>;

/// One flat region of a mesh. Points of its plane are origin + a e1 + b e2 with (a, b) its 2D
/// coordinates; origin = offset * normal.
struct PlanarRegion {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< outward unit normal (area-weighted)
  double offset = 0.0;                                ///< normal . p for p on the plane [m]
  Eigen::Vector3d e1 = Eigen::Vector3d::UnitX();      ///< in-plane axis
  Eigen::Vector3d e2 = Eigen::Vector3d::UnitY();      ///< normal x e1
  double area = 0.0;                                  ///< [m^2]
  std::vector<int> triangles;                         ///< indices into the mesh's triangles
  std::vector<Triangle2d> shape;                      ///< those triangles in 2D
  std::vector<Segment2d> boundary;  ///< edges used by one of its triangles only, in 2D

  Eigen::Vector2d ToPlane(const Eigen::Vector3d& p_O) const;
  Eigen::Vector3d ToObject(const Eigen::Vector2d& ab) const;
  /// Distance from `ab` to the region (0 inside it) [m].
  double DistanceOutside(const Eigen::Vector2d& ab) const;
  /// How deep the region's boundary reaches into the square of half edge `half` centred at
  /// `centre` with edges along `axis` and its normal (0 when no boundary point is inside) [m].
  /// A square whose centre is in the region and whose depth is 0 lies inside the region.
  double BoundaryDepthInSquare(const Eigen::Vector2d& centre, const Eigen::Vector2d& axis,
                               double half) const;
};

/// The mesh's planar regions, largest area first. Vertices closer than 1e-9 m are one vertex
/// (meshes split at sharp edges stay connected); degenerate triangles belong to none.
std::vector<PlanarRegion> FindPlanarRegions(const SurfaceMesh& mesh,
                                            const PlaneTolerance& tolerance = {});

/// Distance from `p_O` to the mesh's surface [m] (brute force over the triangles).
double DistanceToSurface(const SurfaceMesh& mesh, const Eigen::Vector3d& p_O);

}  // namespace vfg::cam
