# vfgrasp_app: the command-line subcommands (a library, so end-to-end tests can call them), each
# registered beside its options struct, and the thin `vfgrasp` executable that dispatches to them.
add_library(vfgrasp_app cli.cc machine.cc image_io.cc subprocess.cc slurm_submit.cc
  status_command.cc run_command.cc render_command.cc bench_command.cc bench_decompose_command.cc bench_result.cc
  sweep_command.cc dataset_command.cc tags_command.cc tags_placement.cc)
target_link_libraries(vfgrasp_app PUBLIC vfgrasp_run vfgrasp_cosim vfgrasp_sweep vfgrasp_dataset
  CLI11::CLI11 PRIVATE spdlog::spdlog fmt::fmt opencv_imgcodecs opencv_imgproc
  nlohmann_json::nlohmann_json)
vfgrasp_target_flags(vfgrasp_app)

add_executable(vfgrasp main.cc)
target_link_libraries(vfgrasp PRIVATE vfgrasp_app CLI11::CLI11)
set_target_properties(vfgrasp PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
vfgrasp_target_flags(vfgrasp)
