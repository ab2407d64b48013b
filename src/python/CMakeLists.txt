# The Python module `vfgrasp` (pybind11, Debian's pybind11-dev): scenarios, runs, steppable
# episodes, and Python controllers/estimators in the loop. Built into build/python/.
pybind11_add_module(vfgrasp_python MODULE module.cc conversions.cc frame.cc py_controller.cc
  py_estimator.cc episode_bindings.cc scenario_bindings.cc)
set_target_properties(vfgrasp_python PROPERTIES OUTPUT_NAME vfgrasp
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
target_link_libraries(vfgrasp_python PRIVATE vfgrasp_run vfgrasp_cosim fmt::fmt
  nlohmann_json::nlohmann_json opencv_core)
vfgrasp_target_flags(vfgrasp_python)
