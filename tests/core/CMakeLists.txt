vfgrasp_add_test(core_test SOURCES rotation_test.cc config_node_test.cc field_list_test.cc
  record_fields_test.cc path_name_test.cc mesh_import_test.cc LIBS vfgrasp_core)
