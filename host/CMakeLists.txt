# The gazeflow executable and its I/O. host/cli/*.cc are subcommands that register
# themselves, so they are compiled into the executable (not a static library).
file(GLOB_RECURSE host_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(FILTER host_sources EXCLUDE REGEX "/host/(main\\.cc|cli/)")
# libpng directly for PNG frames: errors as Status values instead of its stderr lines.
find_package(PNG REQUIRED)
# Eclipse Mosquitto's client library for the live MQTT output (host/live).
find_package(PkgConfig REQUIRED)
pkg_check_modules(MOSQUITTO REQUIRED IMPORTED_TARGET libmosquitto)
add_library(gazeflow_host STATIC ${host_sources})
target_link_libraries(gazeflow_host
  PUBLIC gazeflow_graph gazeflow_engine gazeflow_kernels
         opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio opencv_calib3d
         opencv_objdetect TBB::tbb PNG::PNG PkgConfig::MOSQUITTO)

file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cc)
add_executable(gazeflow main.cc ${cli_sources})
target_link_libraries(gazeflow PRIVATE gazeflow_host)
set_target_properties(gazeflow PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
