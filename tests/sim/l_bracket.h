#pragma once
// A test object: an equal-legged L-bracket extruded along y, moved to its centre of mass and
// turned 45 degrees about y so that its principal axes are the mesh axes; it then stands as a
// "tent" with its inner corner (the L's concave edge) on top of its hollow, facing down (-z).

#include <Eigen/Geometry>
#include <cmath>
#include <vector>

#include "model/mass_properties.h"
#include "model/mesh.h"
#include "model/object_model.h"

namespace vfg::testing {

/// The prism over a polygon `ring` in (x, z), counter-clockwise there, `width` long along y;
/// each cap a fan from ring[fan] (which must see every other vertex). Outward winding.
inline model::TriangleMesh ExtrudedMesh(const std::vector<Eigen::Vector2d>& ring, int fan,
                                        double width) {
  const int n = static_cast<int>(ring.size());
  model::TriangleMesh mesh;
  for (double y : {-width / 2, width / 2})
    for (const Eigen::Vector2d& p : ring) mesh.vertices.emplace_back(p.x(), y, p.y());
  // Counter-clockwise in (x, z) is clockwise seen from +y: the y = -w/2 cap keeps the order.
  for (int k = 1; k + 1 < n; ++k) {
    const int a = fan, b = (fan + k) % n, c = (fan + k + 1) % n;
    mesh.triangles.push_back({a, b, c});
    mesh.triangles.push_back({a + n, c + n, b + n});
  }
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    mesh.triangles.push_back({i, j + n, j});
    mesh.triangles.push_back({i, i + n, j + n});
  }
  return mesh;
}

/// The L's cross-section: legs of `leg` along +x and +z from the outer corner, `thick` thick;
/// index 3 is the inner corner. `hull` drops it (the section's convex hull).
inline std::vector<Eigen::Vector2d> LSection(double leg, double thick, bool hull) {
  std::vector<Eigen::Vector2d> ring = {{0, 0},         {leg, 0},     {leg, thick},
                                       {thick, thick}, {thick, leg}, {0, leg}};
  if (hull) ring.erase(ring.begin() + 3);
  return ring;
}

/// The bracket as a rigid object (density 1000 kg/m^3): COM at the origin, principal axes =
/// mesh axes, the inner corner facing -z. With `hull`, the same mass properties but the mesh is
/// the bracket's convex hull.
inline model::RigidObjectModel LBracketObject(bool hull = false, double leg = 0.06,
                                              double thick = 0.01, double width = 0.08) {
  const model::TriangleMesh solid = ExtrudedMesh(LSection(leg, thick, false), 3, width);
  model::TriangleMesh mesh = hull ? ExtrudedMesh(LSection(leg, thick, true), 0, width) : solid;
  const model::MeshMassProperties raw =
      model::ComputeMassProperties(solid, model::MassSource::Density(1000));
  // The L's inside, (1, 0, 1)/sqrt(2) from the outer corner, turned to -z.
  const Eigen::Matrix3d R = Eigen::AngleAxisd(3 * M_PI / 4, Eigen::Vector3d::UnitY()).matrix();
  for (Eigen::Vector3d& v : mesh.vertices) v = R * (v - raw.com);
  model::RigidObjectModel object;
  object.name = hull ? "l_bracket_hull" : "l_bracket";
  object.mass = raw.mass;
  object.inertia_diag = (R * raw.inertia_com * R.transpose()).diagonal();
  object.mesh = std::move(mesh);
  return object;
}

}  // namespace vfg::testing
