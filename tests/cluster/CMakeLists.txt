# The live Slurm test: one process (one private cluster) for all its cases, so it is registered
# as a single ctest entry rather than discovered case by case.
add_executable(slurm_live_test slurm_live_test.cc live_slurm.cc)
target_link_libraries(slurm_live_test PRIVATE vfgrasp_app opencv_imgcodecs opencv_imgproc
  nlohmann_json::nlohmann_json fmt::fmt GTest::gtest GTest::gtest_main)
target_include_directories(slurm_live_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(slurm_live_test PRIVATE VFGRASP_SOURCE_ROOT="${VFGRASP_SOURCE_ROOT}"
  VFGRASP_EXECUTABLE="$<TARGET_FILE:vfgrasp>")
vfgrasp_target_flags(slurm_live_test)
add_dependencies(slurm_live_test vfgrasp)
add_test(NAME slurm.live COMMAND slurm_live_test)
set_tests_properties(slurm.live PROPERTIES TIMEOUT 1200)
