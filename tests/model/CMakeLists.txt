vfgrasp_add_test(model_test
  SOURCES kinematics_test.cc hand_arm_model_test.cc object_model_test.cc
  LIBS vfgrasp_model)
