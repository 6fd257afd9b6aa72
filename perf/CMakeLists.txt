# Google Benchmark programs; each prints ratios and writes JSON under perf/results/.
find_package(benchmark REQUIRED)
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cc)
foreach(src ${bench_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE gazeflow_host benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE
    GAZEFLOW_OPENCV_SAMPLES="/usr/share/doc/opencv-doc/examples/data"
    GAZEFLOW_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    GAZEFLOW_BINARY_DIR="${CMAKE_BINARY_DIR}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/perf)
endforeach()
