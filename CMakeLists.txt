# gazeflow: stereo driver head-pose, gaze and distraction engine.
cmake_minimum_required(VERSION 3.25)
project(gazeflow VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

include(cmake/ccache.cmake)

option(GAZEFLOW_NATIVE "Tune the CPU kernels for this machine (-march=native)" ON)
option(GAZEFLOW_BUILD_TESTS "Build the GoogleTest suite" ON)
option(GAZEFLOW_BUILD_PERF "Build the Google Benchmark programs" ON)
option(GAZEFLOW_BUILD_PYTHON "Build the Python module (pybind11; docs/python.md)" ON)
# -fPIC everywhere: the Python module links the static libraries into a shared object.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(GAZEFLOW_BUILD_PYTHON)
  if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)  # Debian's, not a pyenv or venv python in PATH
  endif()
  find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
endif()

find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio calib3d objdetect features2d)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(Vulkan REQUIRED)
find_package(Ceres REQUIRED)
find_program(GLSLANG_VALIDATOR glslangValidator REQUIRED)

add_compile_options(-Wall -Wextra -Wno-unused-parameter -Wno-deprecated-enum-enum-conversion)
if(GAZEFLOW_NATIVE)
  add_compile_options(-march=native)
endif()

# Sanitizer build (preset "asan", scripts/test-sanitize): a -fsanitize= list such as
# "address,undefined"; empty is off. Any UBSan finding aborts, so the test fails.
set(GAZEFLOW_SANITIZE "" CACHE STRING "Sanitizers for -fsanitize= (e.g. address,undefined); empty: off")
if(GAZEFLOW_SANITIZE)
  # -O1 -g1: fast enough to run, line tables for the reports, and the least compile time
  # (full -g costs a third more on the template-heavy sources).
  add_compile_options(-fsanitize=${GAZEFLOW_SANITIZE} -fno-omit-frame-pointer -O1 -g1)
  if(GAZEFLOW_SANITIZE MATCHES "undefined")
    add_compile_options(-fno-sanitize-recover=undefined)
  endif()
  add_link_options(-fsanitize=${GAZEFLOW_SANITIZE})
endif()

# Every module includes from the repository root: #include "kernels/ncc.h".
include_directories(${CMAKE_SOURCE_DIR})

add_subdirectory(base)
add_subdirectory(shaders)
add_subdirectory(kernels)
add_subdirectory(engine)
add_subdirectory(graph)
add_subdirectory(host)

if(GAZEFLOW_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(GAZEFLOW_BUILD_PERF)
  add_subdirectory(perf)
endif()
