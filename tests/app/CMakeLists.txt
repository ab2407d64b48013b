vfgrasp_add_test(app_test
  SOURCES run_command_test.cc output_dir_test.cc render_command_test.cc slurm_submit_test.cc
    cli_test.cc status_command_test.cc tags_command_test.cc
  LIBS vfgrasp_app nlohmann_json::nlohmann_json opencv_imgcodecs)
target_compile_definitions(app_test PRIVATE VFGRASP_EXECUTABLE="$<TARGET_FILE:vfgrasp>")
add_dependencies(app_test vfgrasp)

vfgrasp_add_test(app_corpus_test
  SOURCES bad_input_corpus_test.cc
  LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(app_corpus_test PRIVATE VFGRASP_EXECUTABLE="$<TARGET_FILE:vfgrasp>")
add_dependencies(app_corpus_test vfgrasp)
