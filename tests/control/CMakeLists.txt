vfgrasp_add_test(control_test
  SOURCES grasp_controller_test.cc controller_config_test.cc virtual_frame_test.cc
    switching_controller_test.cc
  LIBS vfgrasp_control)
