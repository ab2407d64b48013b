#pragma once
// The parts of loading an object that `vfgrasp tags` shares with LoadObjectUrdf: what a one-link
// object URDF says, its mesh with the URDF's scale, where the mesh's mass comes from, the frame
// check and the planar faces.

#include <Eigen/Core>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "model/mass_properties.h"
#include "model/mesh.h"

namespace vfg::model {

/// What a one-link object URDF says, before its mesh is read.
struct ObjectUrdf {
  std::string name;
  std::filesystem::path urdf_file;  ///< absolute
  std::filesystem::path mesh_file;  ///< the collision mesh (also the visual)
  Eigen::Vector3d mesh_scale = Eigen::Vector3d::Ones();
  std::optional<MassProperties> inertial;  ///< absent: computed from the mesh
  Eigen::Vector4d rgba = Eigen::Vector4d(0.8, 0.7, 0.5, 1.0);
};

/// Reads the URDF's link: one mesh collision at the link origin, an optional diagonal inertial
/// with a positive mass. Throws vfg::Error naming the file.
ObjectUrdf ReadObjectUrdf(const std::filesystem::path& urdf_file);

/// A mesh file with a per-axis scale (> 0), e.g. a URDF <mesh scale>.
TriangleMesh LoadScaledMesh(const std::filesystem::path& file, const Eigen::Vector3d& scale);

/// The mesh's mass: the <inertial>'s mass, else kDefaultDensity.
MassSource ObjectMassSource(const ObjectUrdf& urdf);

/// Whether the mesh frame is principal at the COM: the COM within 1e-6 bounding radii of the
/// origin and the products of inertia within 1e-6 of the largest moment.
bool PrincipalAtOrigin(const MeshMassProperties& p, double bounding_radius);

/// A planar face: the triangles with the same outward normal and plane, merged.
struct PlanarFace {
  Eigen::Vector3d normal;  ///< outward unit normal (of the face's first triangle)
  double offset = 0.0;     ///< normal . p for its points p [m]
  double area = 0.0;       ///< [m^2]
  int triangles = 0;
};

/// The mesh's planar faces, in order of their first triangle (RigidObjectModel::faces).
std::vector<PlanarFace> MergePlanarFaces(const TriangleMesh& mesh);

}  // namespace vfg::model
