# vfgrasp_sim: the Bullet world (double precision), soft-fingertip contact, ground truth.
add_library(vfgrasp_sim soft_contact.cc physics_config.cc fingertip_constraint.cc simulation.cc
  convex_decomposition.cc decomposition_cache.cc)
target_link_libraries(vfgrasp_sim PUBLIC vfgrasp_model vfgrasp_core PRIVATE PkgConfig::BULLET HACD-float64 nettle fmt::fmt)
# Bullet's headers are third-party: no warnings from them.
target_include_directories(vfgrasp_sim SYSTEM PRIVATE ${BULLET_INCLUDE_DIRS})
vfgrasp_target_flags(vfgrasp_sim)
