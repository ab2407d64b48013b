# vfgrasp_run: what a run writes and how (staged output folders, the progress line, the plots, the
# version string) and one scenario run into its folder; shared by the CLI (src/app) and the
# Python module, without the command layer.
find_package(Git QUIET)
set(VFGRASP_GIT_REVISION "unknown")
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} -C ${PROJECT_SOURCE_DIR} describe --always --dirty
                  OUTPUT_VARIABLE VFGRASP_GIT_REVISION OUTPUT_STRIP_TRAILING_WHITESPACE
                  ERROR_QUIET)
endif()

add_library(vfgrasp_run version.cc output_dir.cc progress.cc plot.cc run_scenario.cc)
target_link_libraries(vfgrasp_run PUBLIC vfgrasp_cosim PRIVATE spdlog::spdlog fmt::fmt
  nlohmann_json::nlohmann_json)
target_compile_definitions(vfgrasp_run PRIVATE
  VFGRASP_VERSION="${PROJECT_VERSION}+${VFGRASP_GIT_REVISION}"
  VFGRASP_SOURCE_ROOT="${VFGRASP_SOURCE_ROOT}")
vfgrasp_target_flags(vfgrasp_run)
