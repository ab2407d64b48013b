# vfgrasp_control: the paper's controller (eqs. 11-20) and the virtual frame. No Bullet, no images.
add_library(vfgrasp_control grasp_controller.cc controller_config.cc virtual_frame.cc
  switching_controller.cc)
target_link_libraries(vfgrasp_control PUBLIC vfgrasp_model vfgrasp_core)
vfgrasp_target_flags(vfgrasp_control)
