# Renderer tests: projection vs cv::projectPoints, depth vs ray casting, mask vs geometry, image
# orientation, tags found by the apriltag detector, diffuse maps, lens distortion, noise, motion blur, errors.
vfgrasp_add_test(camera_render_test
  SOURCES
    lens_distortion_test.cc
    mesh_test.cc
    projection_test.cc
    renderer_test.cc
    tag_render_test.cc
    texture_render_test.cc
  LIBS vfgrasp_camera_render opencv_calib3d apriltag::apriltag)

# Renderers created, used and destroyed on several threads of one process (a process of its own,
# so that no other test's contexts are involved).
vfgrasp_add_test(camera_render_threads_test
  SOURCES renderer_threads_test.cc
  LIBS vfgrasp_camera_render Threads::Threads)
