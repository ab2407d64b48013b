vfgrasp_add_test(control_test
  SOURCES grasp_controller_test.cc controller_config_test.cc virtual_frame_test.cc
    builtin_controllers_test.cc controller_registry_test.cc
  LIBS vfgrasp_control)
