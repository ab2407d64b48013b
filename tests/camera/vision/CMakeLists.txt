# Test-only image generator with exact ground truth (stands in for the renderer).
add_library(vfgrasp_vision_synthetic STATIC synthetic_scene.cc)
target_include_directories(vfgrasp_vision_synthetic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vfgrasp_vision_synthetic PUBLIC vfgrasp_camera opencv_calib3d)
vfgrasp_target_flags(vfgrasp_vision_synthetic)

# Vision tests: detector conventions, cross-check with OpenCV aruco, photometric verification,
# pose recovery and gates, configs, the benchmark.
vfgrasp_add_test(camera_vision_test
  SOURCES
    synthetic_scene_test.cc
    tag_detector_test.cc
    aruco_crosscheck_test.cc
    pose_estimator_test.cc
    multi_view_pose_test.cc
    tag_verifier_test.cc
    vision_pipeline_test.cc
    vision_benchmark_test.cc
  LIBS vfgrasp_camera_vision vfgrasp_vision_synthetic opencv_aruco)

# The same pipeline on real renders, once the OSMesa renderer (camera/render/) is part of the build.
if(TARGET vfgrasp_camera_render)
  vfgrasp_add_test(camera_vision_render_test
    SOURCES vision_render_test.cc
    LIBS vfgrasp_camera_vision vfgrasp_camera_render opencv_aruco opencv_imgproc)
endif()
