vfgrasp_add_test(sweep_test
  SOURCES sweep_config_test.cc sweep_run_test.cc record_lists_test.cc
  LIBS vfgrasp_sweep)
target_compile_definitions(sweep_test PRIVATE VFGRASP_EXECUTABLE="$<TARGET_FILE:vfgrasp>")
add_dependencies(sweep_test vfgrasp)
