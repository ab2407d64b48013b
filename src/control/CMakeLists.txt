# vfgrasp_control: the paper's controller (eqs. 11-20), the virtual frame, the controller
# interface and its registry with the built-in controllers. No Bullet, no images.
add_library(vfgrasp_control grasp_controller.cc controller_config.cc virtual_frame.cc
  fallback_controller.cc controller_registry.cc paper_controller.cc hold_last_controller.cc
  grasp_only_controller.cc)
target_link_libraries(vfgrasp_control PUBLIC vfgrasp_model vfgrasp_core)
vfgrasp_target_flags(vfgrasp_control)
