# vfgrasp_app: the command-line subcommands (a library, so end-to-end tests can call them), and
# the thin `vfgrasp` executable.
find_package(Git QUIET)
set(VFGRASP_GIT_REVISION "unknown")
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} -C ${PROJECT_SOURCE_DIR} describe --always --dirty
                  OUTPUT_VARIABLE VFGRASP_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE
                  ERROR_QUIET)
endif()

add_library(vfgrasp_app version.cc output_dir.cc progress.cc plot.cc machine.cc image_io.cc
  subprocess.cc slurm_submit.cc status_command.cc
  run_command.cc render_command.cc bench_command.cc sweep_command.cc
  dataset_command.cc)
target_link_libraries(vfgrasp_app PUBLIC vfgrasp_cosim vfgrasp_sweep vfgrasp_dataset PRIVATE spdlog::spdlog fmt::fmt
  opencv_imgcodecs opencv_imgproc
  nlohmann_json::nlohmann_json)
target_compile_definitions(vfgrasp_app PRIVATE
  VFGRASP_VERSION="${PROJECT_VERSION}+${VFGRASP_GIT_REVISION}"
  VFGRASP_SOURCE_ROOT="${VFGRASP_SOURCE_ROOT}")
vfgrasp_target_flags(vfgrasp_app)

add_executable(vfgrasp main.cc)
target_link_libraries(vfgrasp PRIVATE vfgrasp_app CLI11::CLI11 spdlog::spdlog)
set_target_properties(vfgrasp PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
vfgrasp_target_flags(vfgrasp)
