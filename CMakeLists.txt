cmake_minimum_required(VERSION 3.25)
project(vfgrasp VERSION 0.1.0 DESCRIPTION "Vision-in-the-loop grasping simulator" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(VFGRASP_WERROR "Treat compiler warnings as errors on vfgrasp targets" OFF)
option(VFGRASP_BUILD_TESTS "Build the GoogleTest suites" ON)
option(VFGRASP_BUILD_PYTHON "Build the Python module (build/python/vfgrasp*.so)" ON)
# The libraries are linked into the Python module too: position-independent code.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

# Dependencies, all from Debian 12 packages (see .ci/install-deps).
find_package(PkgConfig REQUIRED)
# Bullet in double precision: BT_USE_DOUBLE_PRECISION comes with the pkg-config flags and must
# reach every translation unit that includes a Bullet header (only src/sim does).
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs calib3d videoio aruco)
find_package(apriltag REQUIRED)
find_package(assimp REQUIRED)
find_package(Threads REQUIRED)
if(VFGRASP_BUILD_PYTHON)
  # Debian's interpreter, where python3-numpy, python3-pytest and python3-opencv live.
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 CONFIG REQUIRED)
endif()

# Warnings for our own targets only (third-party headers are included as SYSTEM).
function(vfgrasp_target_flags target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  if(VFGRASP_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# Where the executable finds assets/ and experiments/ when run from the build tree.
set(VFGRASP_SOURCE_ROOT "${CMAKE_CURRENT_SOURCE_DIR}")

add_subdirectory(src)
add_subdirectory(camera)

if(VFGRASP_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
