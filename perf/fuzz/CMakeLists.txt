# libFuzzer targets for the parsers of outside input (docs/fuzzing.md). A standalone project,
# not part of the main build: it compiles only the parsers' sources with clang,
# -fsanitize=fuzzer,address,undefined, and links OpenCV from the system.
#
#   CC=clang CXX=clang++ cmake -S perf/fuzz -B build-fuzz -G Ninja && ninja -C build-fuzz
#
# or simply perf/fuzz/run.sh, which also runs them.
cmake_minimum_required(VERSION 3.25)
project(gazeflow_fuzz LANGUAGES CXX)

if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "libFuzzer needs clang: configure with CC=clang CXX=clang++")
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

get_filename_component(GAZEFLOW_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)
include(${GAZEFLOW_ROOT}/cmake/ccache.cmake)

find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)

# Sanitizers on everything we compile; UB is an error (no recovery), so libFuzzer keeps the
# input. _GLIBCXX_ASSERTIONS bounds-checks std::vector/std::string indexing (ABI-neutral).
# No NDEBUG: the assertions of JsonWriter stay on.
set(GAZEFLOW_FUZZ_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=all)
add_compile_options(-O1 -g -fno-omit-frame-pointer ${GAZEFLOW_FUZZ_SANITIZERS}
                    -D_GLIBCXX_ASSERTIONS -Wall -Wextra -Wno-unused-parameter)
add_link_options(${GAZEFLOW_FUZZ_SANITIZERS})

# The parsers (all of host/io, and host/run's session lists: a static library, so only what a fuzzer calls is linked) and the
# little of engine/ they need, coverage-instrumented for libFuzzer.
find_package(PNG REQUIRED)
find_package(nlohmann_json REQUIRED)  # host/io/json.cc
find_package(Eigen3 REQUIRED NO_MODULE)  # host/io/openface_csv.cc
file(GLOB io_sources CONFIGURE_DEPENDS ${GAZEFLOW_ROOT}/host/io/*.cc)
add_library(gazeflow_fuzz_parsers STATIC ${io_sources}
  ${GAZEFLOW_ROOT}/engine/analytics/task_timeline.cc
  ${GAZEFLOW_ROOT}/engine/analytics/event.cc
  ${GAZEFLOW_ROOT}/engine/geometry/stereo_rig.cc
  # The session lists and job script of batch/slurm (the manifest and slurm_script targets).
  ${GAZEFLOW_ROOT}/host/run/manifest.cc
  ${GAZEFLOW_ROOT}/host/run/slurm_job.cc
  ${GAZEFLOW_ROOT}/host/run/batch_share.cc
  targets.cc)
target_compile_options(gazeflow_fuzz_parsers PRIVATE -fsanitize=fuzzer-no-link)
target_include_directories(gazeflow_fuzz_parsers PUBLIC ${GAZEFLOW_ROOT})
target_link_libraries(gazeflow_fuzz_parsers PUBLIC
  opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio PNG::PNG
  nlohmann_json::nlohmann_json Eigen3::Eigen)

# One fuzzer per <name>_fuzz.cc; its seeds are corpus/<name>/, its dictionary <name>.dict.
file(GLOB fuzz_mains CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_fuzz.cc)
foreach(main ${fuzz_mains})
  get_filename_component(name ${main} NAME_WE)
  add_executable(${name} ${main})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE gazeflow_fuzz_parsers)
endforeach()
