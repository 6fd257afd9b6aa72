# One GoogleTest executable per source layer; tests/<layer>/ mirrors <layer>/.
find_package(GTest REQUIRED)
include(GoogleTest)

# Real-data fixtures installed by scripts/setup (opencv-doc, opencv-data, python3-skimage).
set(GAZEFLOW_OPENCV_SAMPLES /usr/share/doc/opencv-doc/examples/data CACHE PATH "opencv-doc sample data")
add_library(gazeflow_test_support INTERFACE)
target_compile_definitions(gazeflow_test_support INTERFACE
  GAZEFLOW_OPENCV_SAMPLES="${GAZEFLOW_OPENCV_SAMPLES}"
  GAZEFLOW_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  GAZEFLOW_BINARY="$<TARGET_FILE:gazeflow>"
  GAZEFLOW_WEB_NODE_MODULES="${CMAKE_BINARY_DIR}/web/node_modules")

# The CLI tests run the gazeflow binary itself, on lavapipe too: in sanitizer builds it keeps
# dlclose'd libraries mapped as the test executables do (docs/sanitizers.md).
if(GAZEFLOW_SANITIZE)
  target_sources(gazeflow PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/sanitize/keep_libraries_loaded.cc)
endif()

# One executable per test folder (tests/host/sim -> tests_host_sim), so folders build alone.
file(GLOB_RECURSE all_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
set(test_dirs)
foreach(t ${all_tests})
  get_filename_component(d ${t} DIRECTORY)
  list(APPEND test_dirs ${d})
endforeach()
list(REMOVE_DUPLICATES test_dirs)
foreach(d ${test_dirs})
  file(RELATIVE_PATH rel ${CMAKE_CURRENT_SOURCE_DIR} ${d})
  string(REPLACE "/" "_" exe "tests_${rel}")
  file(GLOB dir_tests CONFIGURE_DEPENDS ${d}/*_test.cc)
  add_executable(${exe} ${dir_tests})
  target_link_libraries(${exe} PRIVATE gazeflow_host gazeflow_test_support
                        GTest::gtest GTest::gtest_main)
  if(GAZEFLOW_SANITIZE)
    target_sources(${exe} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/sanitize/keep_libraries_loaded.cc)
  endif()
  # The subcommands' argument parser lives in the executable, not in gazeflow_host.
  if(exe STREQUAL "tests_host_cli")
    target_sources(${exe} PRIVATE ${CMAKE_SOURCE_DIR}/host/cli/args.cc)
  endif()
  add_dependencies(${exe} gazeflow)
  gtest_discover_tests(${exe} WORKING_DIRECTORY ${CMAKE_BINARY_DIR}
                       DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 1200)
endforeach()

# The Python module's tests (pytest), on Debian's python3 with build/python first in the path.
if(GAZEFLOW_BUILD_PYTHON)
  add_test(NAME python.gazeflow
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/host/python/test_gazeflow.py)
  set_tests_properties(python.gazeflow PROPERTIES TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;GAZEFLOW_BINARY=$<TARGET_FILE:gazeflow>;PYTHONDONTWRITEBYTECODE=1")
  add_dependencies(tests_host_run _gazeflow)
endif()

# The repository stands alone: README.md and docs/ refer to nothing outside it, and source
# comments cite docs/ or the thesis, not issue numbers (scripts/check-standalone).
add_test(NAME repo.standalone COMMAND ${CMAKE_SOURCE_DIR}/scripts/check-standalone
         WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
