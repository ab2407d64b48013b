#pragma once
// Visual geometry of a body as described in URDF (what the camera draws).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <filesystem>

namespace vfg::model {

/// One visual element of a body, in the body frame.
struct VisualGeometry {
  enum class Kind { kBox, kSphere, kCylinder, kMesh };
  Kind kind = Kind::kBox;
  /// Box: full extents (x, y, z); sphere: (radius, -, -); cylinder: (radius, length, -) along z.
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  /// Mesh file (absolute) and scale, for kMesh.
  std::filesystem::path mesh_file;
  Eigen::Vector3d mesh_scale = Eigen::Vector3d::Ones();
  /// Pose of the geometry in the body frame.
  Eigen::Isometry3d X_BG = Eigen::Isometry3d::Identity();
  /// Colour (linear RGB and alpha in [0, 1]).
  Eigen::Vector4d rgba = Eigen::Vector4d(0.7, 0.7, 0.7, 1.0);
};

}  // namespace vfg::model
