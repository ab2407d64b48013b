# Test-only image generator with exact ground truth (stands in for the renderer).
add_library(vfgrasp_vision_synthetic STATIC synthetic_scene.cc)
target_include_directories(vfgrasp_vision_synthetic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vfgrasp_vision_synthetic PUBLIC vfgrasp_camera opencv_calib3d)
vfgrasp_target_flags(vfgrasp_vision_synthetic)

vfgrasp_add_test(camera_vision_test
  SOURCES tag_detector_test.cc
  LIBS vfgrasp_camera_vision vfgrasp_vision_synthetic opencv_aruco opencv_imgcodecs)
