# vfgrasp_model: hand-arm and object descriptions (URDF via urdfdom), FK and Jacobians.
add_library(vfgrasp_model mesh.cc urdf_util.cc hand_arm_model.cc object_model.cc kinematics.cc)
target_link_libraries(vfgrasp_model PUBLIC vfgrasp_core Eigen3::Eigen PRIVATE PkgConfig::URDFDOM fmt::fmt)
vfgrasp_target_flags(vfgrasp_model)
