#pragma once
// Mass properties of a closed triangle mesh by exact polyhedral integration: the mesh is a sum of
// signed tetrahedra (a reference point, triangle), each integrated in closed form (divergence
// theorem), so volume, centre of mass and the full inertia tensor are exact up to rounding.

#include <Eigen/Core>

#include "model/mesh.h"

namespace vfg::model {

/// Where a mesh's mass comes from: a uniform density [kg/m^3] or a total mass [kg].
struct MassSource {
  enum class Kind { kDensity, kMass };
  Kind kind = Kind::kDensity;
  double value = 1000.0;

  static MassSource Density(double kg_per_m3) { return {Kind::kDensity, kg_per_m3}; }
  static MassSource Mass(double kg) { return {Kind::kMass, kg}; }
};

/// vfgrasp's default density for an object without a stated mass [kg/m^3] (water; most
/// plastics are 900-1400).
inline constexpr double kDefaultDensity = 1000.0;

/// Mass, centre of mass (link frame) and diagonal inertia about the CoM, as a URDF <inertial>
/// whose axes are the link's states them.
struct MassProperties {
  double mass = 0.0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  Eigen::Vector3d inertia_diag = Eigen::Vector3d::Zero();
};

/// A solid's mass properties, all in the mesh frame M.
struct MeshMassProperties {
  double volume = 0.0;                                    ///< [m^3]; < 0 if the mesh winds inward
  double mass = 0.0;                                      ///< [kg]
  Eigen::Vector3d com = Eigen::Vector3d::Zero();          ///< centre of mass [m]
  Eigen::Matrix3d inertia_com = Eigen::Matrix3d::Zero();  ///< about the COM, axes of M [kg m^2]
  Eigen::Vector3d principal_moments = Eigen::Vector3d::Zero();  ///< ascending [kg m^2]
  /// Columns: principal axes in M (right-handed), in the order of the moments.
  Eigen::Matrix3d principal_axes = Eigen::Matrix3d::Identity();

  /// Inertia about `point` (axes of M), by the parallel-axis theorem.
  Eigen::Matrix3d InertiaAbout(const Eigen::Vector3d& point) const;
};

/// Integrates `mesh` as a solid (it must be closed; CheckSolidMesh says whether it is) with the
/// mass `source` gives. The signed volume is kept; mass and inertia scale with it, so an
/// inward-wound mesh gives a negative volume and negative mass.
MeshMassProperties ComputeMassProperties(const TriangleMesh& mesh, const MassSource& source);

}  // namespace vfg::model
