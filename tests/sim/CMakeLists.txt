vfgrasp_add_test(sim_test
  SOURCES bullet_kinematics_test.cc soft_contact_test.cc simulation_test.cc
    convex_decomposition_test.cc non_convex_object_test.cc
  LIBS vfgrasp_sim vfgrasp_control)
