#pragma once
// Description of the grasped rigid object (the triangular prism): mass properties and a convex
// mesh in its body frame, loaded from a one-link URDF.
//
// Frames. F: the mesh file's own frame (the URDF link frame; BOP models keep theirs). O: the
// body frame, the principal frame at the centre of mass (model::PrincipalFrame), which the
// physics, the controller (the paper's x and R), the trace and the tags use. Everything here is
// in O; X_OF relates the two. The prism's F is principal at its centroid, so O = F exactly.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <filesystem>
#include <string>
#include <vector>

#include "model/mesh.h"
#include "model/visual.h"

namespace vfg::model {

/// A planar face of the object's mesh: points p on it satisfy normal . p = offset (body frame).
struct ObjectFace {
  Eigen::Vector3d normal;  ///< outward unit normal
  double offset = 0.0;     ///< distance from the CoM to the face plane [m] (Y_i in the paper)
};

struct RigidObjectModel {
  std::string name;
  std::filesystem::path urdf_file;
  double mass = 0.0;                                       ///< [kg]
  Eigen::Vector3d inertia_diag = Eigen::Vector3d::Zero();  ///< principal inertia [kg m^2]
  /// The mesh file's frame F in the body frame O: p_O = X_OF p_F (identity for the prism).
  Eigen::Isometry3d X_OF = Eigen::Isometry3d::Identity();
  TriangleMesh mesh;  ///< collision and visual mesh, body frame O [m]
  std::filesystem::path mesh_file;
  Eigen::Vector4d rgba = Eigen::Vector4d(0.8, 0.7, 0.5, 1.0);
  std::vector<ObjectFace> faces;  ///< coplanar triangles merged

  /// Index of the face whose outward normal is closest to `normal_O` (body frame).
  int NearestFace(const Eigen::Vector3d& normal_O) const;
};

/// Loads the object from a URDF with one link, an optional inertial and one mesh collision (also
/// used as the visual), and expresses it in its principal frame O at the centre of mass (the
/// URDF's inertial, or the mesh's own when it has none). Throws vfg::Error naming the file and
/// the problem.
RigidObjectModel LoadObjectUrdf(const std::filesystem::path& urdf_file);

}  // namespace vfg::model
