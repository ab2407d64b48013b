#pragma once
// Small helpers shared by the URDF loaders (urdfdom types to Eigen, strict inertial reading).

#include <urdf_model/model.h>
#include <urdf_world/types.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <filesystem>
#include <string>

#include "model/mass_properties.h"
#include "model/visual.h"

namespace vfg::model {

/// Parses a URDF file; throws vfg::Error if it is missing or invalid.
urdf::ModelInterfaceSharedPtr ParseUrdfFile(const std::filesystem::path& file);

/// urdfdom pose to an Eigen isometry.
Eigen::Isometry3d ToIsometry(const urdf::Pose& pose);

/// Reads a link's inertial; throws unless its axes are the link's and it is diagonal.
MassProperties ReadDiagonalInertial(const urdf::Link& link, const std::string& file);

/// Converts one URDF visual; X_BL places the link in its body. Mesh paths resolve against `dir`.
VisualGeometry ReadVisual(const urdf::Visual& visual, const std::filesystem::path& dir,
                          const Eigen::Isometry3d& X_BL, const std::string& file,
                          const std::string& link);

}  // namespace vfg::model
