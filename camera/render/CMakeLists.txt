# vfgrasp_camera_render: headless OSMesa renderer of a plain scene description (RGB, depth along
# the optical axis, instance mask), lens distortion by remap, motion blur, seeded pixel noise.
# OSMesa/GL headers stay inside this directory's .cc files and gl_resources.h / shaders.h.
add_library(vfgrasp_camera_render
  gl_resources.cc
  lens_distortion.cc
  mesh.cc
  projection.cc
  render_benchmark.cc
  renderer.cc
  scene.cc
  shaders.cc
  texture.cc
)
target_link_libraries(vfgrasp_camera_render
  PUBLIC vfgrasp_camera opencv_core opencv_imgproc
  PRIVATE PkgConfig::OSMESA opencv_imgcodecs)
vfgrasp_target_flags(vfgrasp_camera_render)
