# vfgrasp_camera: scene -> image -> tag detections -> object pose. Depends on src/core only
# (never on the simulation, the model or the controller).
add_library(vfgrasp_camera
  camera_model.cc
  tag_layout.cc
  tag_layout_yaml.cc
  planar_regions.cc
  inscribed_rectangle.cc
  tag_placement.cc
  tag_surface_check.cc
  tag_family.cc
  tag_visibility.cc
  image_noise.cc
  auto_exposure.cc
  opencv_camera.cc
)
target_include_directories(vfgrasp_camera PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(vfgrasp_camera
  PUBLIC vfgrasp_core Eigen3::Eigen opencv_core opencv_imgproc opencv_calib3d
  PRIVATE apriltag::apriltag)
vfgrasp_target_flags(vfgrasp_camera)

# vfgrasp_camera_render (OSMesa renderer) and vfgrasp_camera_vision (AprilTag + PnP) build on it.
foreach(part render vision)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
