# vfgrasp_core: time, rotations, errors, strict YAML config reading. Used by src/ and camera/.
add_library(vfgrasp_core rotation.cc config_node.cc obj_file.cc mesh_import.cc field_list.cc record_fields.cc shard.cc files.cc
  path_name.cc)
target_include_directories(vfgrasp_core PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(vfgrasp_core PUBLIC Eigen3::Eigen yaml-cpp fmt::fmt nlohmann_json::nlohmann_json
  PRIVATE assimp::assimp)
vfgrasp_target_flags(vfgrasp_core)
