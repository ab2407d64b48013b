# GoogleTest suites mirroring src/ and camera/. Each suite is one executable registered with
# ctest through gtest_discover_tests, so `ctest -j2` runs test cases in parallel.
include(GoogleTest)

# vfgrasp_add_test(NAME SOURCES a.cc b.cc LIBS lib1 lib2)
function(vfgrasp_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR})
  target_compile_definitions(${name} PRIVATE VFGRASP_SOURCE_ROOT="${VFGRASP_SOURCE_ROOT}")
  vfgrasp_target_flags(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

foreach(dir core model sim control cosim app camera sweep dataset cluster)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

# The include graph: inside each folder a lower file never includes a higher one, and the
# folders include one another one way (a cycle fails, naming the includes that make it).
if(NOT Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
add_test(NAME include_graph
         COMMAND ${Python_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/include_graph_test.py
                 ${PROJECT_SOURCE_DIR})

# The Python module's tests (pytest from Debian), one ctest entry per file.
if(VFGRASP_BUILD_PYTHON)
  file(GLOB python_tests ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
  foreach(test_file ${python_tests})
    get_filename_component(test_name ${test_file} NAME_WE)
    add_test(NAME python.${test_name}
             COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test_file}
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(python.${test_name} PROPERTIES TIMEOUT 600 ENVIRONMENT
      "PYTHONPATH=${PROJECT_BINARY_DIR}/python:${PROJECT_SOURCE_DIR}/experiments/python;VFGRASP_BIN=$<TARGET_FILE:vfgrasp>;PYTHONDONTWRITEBYTECODE=1")
  endforeach()
endif()

# The documentation's links (tests/docs/check_links.py: dead relative links and anchors, links
# leaving the repository, README sections named in code comments) and the check's own test.
add_test(NAME docs.links COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_links.py
                                 ${PROJECT_SOURCE_DIR})
add_test(NAME docs.check_links_test
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs/check_links_test.py)
set_tests_properties(docs.links docs.check_links_test PROPERTIES TIMEOUT 120)
