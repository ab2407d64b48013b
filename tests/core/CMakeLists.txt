vfgrasp_add_test(core_test SOURCES rotation_test.cc config_node_test.cc LIBS vfgrasp_core)
