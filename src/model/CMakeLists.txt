# vfgrasp_model: hand-arm and object descriptions (URDF via urdfdom), FK and Jacobians.
add_library(vfgrasp_model mesh.cc mass_properties.cc mesh_checks.cc urdf_util.cc hand_arm_model.cc object_model.cc object_urdf.cc kinematics.cc)
target_link_libraries(vfgrasp_model PUBLIC vfgrasp_core Eigen3::Eigen PRIVATE PkgConfig::URDFDOM fmt::fmt
  spdlog::spdlog)
vfgrasp_target_flags(vfgrasp_model)
