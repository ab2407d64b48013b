vfgrasp_add_test(model_test
  SOURCES kinematics_test.cc hand_arm_model_test.cc object_model_test.cc mass_properties_test.cc
    mesh_checks_test.cc
  LIBS vfgrasp_model)
