vfgrasp_add_test(camera_common_test
  SOURCES camera_model_test.cc tag_layout_test.cc tag_family_test.cc image_noise_test.cc
    opencv_camera_test.cc auto_exposure_test.cc tag_placement_test.cc
  LIBS vfgrasp_camera)

foreach(part render vision)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
