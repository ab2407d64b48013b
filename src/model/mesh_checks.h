#pragma once
// Checks of a mesh used as a solid (its volume, mass and hull are needed), each a vfg::Error
// "FILE: reason" that says what to change.

#include <string>

#include "model/mass_properties.h"
#include "model/mesh.h"

namespace vfg::model {

/// How far a mesh may lie from its own origin: its centre of mass at most this many bounding
/// radii (the largest vertex distance from the COM) away. A mesh in millimetres read as metres,
/// or a part exported in its assembly's frame, fails it.
inline constexpr double kMaxComOffsetInBoundingRadii = 10.0;

/// Closed, manifold and consistently oriented: every edge is used by exactly two triangles, once
/// in each direction. Throws naming the first edge that is not (its vertices and position).
void CheckClosedMesh(const TriangleMesh& mesh, const std::string& file);

/// Largest distance of a vertex from `point` [m].
double BoundingRadius(const TriangleMesh& mesh, const Eigen::Vector3d& point);

/// CheckClosedMesh, then the solid: volume not zero (|V| > 1e-9 of the bounding box's volume),
/// not negative (inward winding is refused: the same file feeds the renderer and the BOP model,
/// which would still draw it inside out), the COM within kMaxComOffsetInBoundingRadii. Returns
/// the mass properties at `source`.
MeshMassProperties CheckSolidMesh(const TriangleMesh& mesh, const MassSource& source,
                                  const std::string& file);

}  // namespace vfg::model
