# The gazeflow executable and its I/O. host/cli/*.cc are subcommands that register
# themselves, so they are compiled into the executable (not a static library).
file(GLOB_RECURSE host_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(FILTER host_sources EXCLUDE REGEX "/host/(main\\.cc|cli/|python/)")
# libpng directly for PNG frames: errors as Status values instead of its stderr lines.
find_package(PNG REQUIRED)
# Eclipse Mosquitto's client library for the live MQTT output (host/live).
find_package(PkgConfig REQUIRED)
pkg_check_modules(MOSQUITTO REQUIRED IMPORTED_TARGET libmosquitto)
# xxHash (libxxhash-dev) for the content fingerprint of session inputs (host/io).
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)
# nlohmann-json for the live payloads, CLI11 for command lines (header-only, Debian packages).
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
# cpp-httplib serves the instructor page of gazeflow live (host/live/web_server.cc). Its
# pkg-config flags add -I/usr/include, which would turn system headers' warnings on for every
# file: only the library and its definitions (as Debian built it), on the one file using it.
find_library(HTTPLIB_LIBRARY cpp-httplib REQUIRED)
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/live/web_server.cc PROPERTIES
  COMPILE_DEFINITIONS "CPPHTTPLIB_OPENSSL_SUPPORT;CPPHTTPLIB_ZLIB_SUPPORT;CPPHTTPLIB_BROTLI_SUPPORT")

# `npm ci` of SRC/package.json (pinned by SRC/package-lock.json) into DEST, rerun when either
# changes; OUTPUT is a file it installs (touched, so that it is newer than the lock file).
find_program(NPM npm REQUIRED)
function(gazeflow_npm_ci src dest output comment)
  add_custom_command(
    OUTPUT ${output}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${dest}
    COMMAND ${CMAKE_COMMAND} -E copy ${src}/package.json ${src}/package-lock.json ${dest}/
    COMMAND ${NPM} ci --no-audit --no-fund --loglevel=error
    COMMAND ${CMAKE_COMMAND} -E touch ${output}
    WORKING_DIRECTORY ${dest}
    DEPENDS ${src}/package.json ${src}/package-lock.json
    COMMENT "npm ci: ${comment}"
    VERBATIM)
endfunction()

# The instructor page (host/live/web/) and mqtt.js's browser bundle, installed from npm into the
# build tree and embedded in the binary.
set(web_src ${CMAKE_CURRENT_SOURCE_DIR}/live/web)
set(web_npm ${CMAKE_BINARY_DIR}/web)
set(mqtt_js ${web_npm}/node_modules/mqtt/dist/mqtt.min.js)
gazeflow_npm_ci(${web_src} ${web_npm} ${mqtt_js} "the instructor page's MQTT client")
set(web_files index.html app.js style.css)
set(web_pairs "mqtt.min.js=${mqtt_js}")
set(web_deps ${mqtt_js})
foreach(f ${web_files})
  list(APPEND web_pairs "${f}=${web_src}/${f}")
  list(APPEND web_deps ${web_src}/${f})
endforeach()
set(embed_script ${CMAKE_SOURCE_DIR}/cmake/embed_files.cmake)
set(web_assets_cc ${CMAKE_CURRENT_BINARY_DIR}/web_assets.cc)
add_custom_command(
  OUTPUT ${web_assets_cc}
  COMMAND ${CMAKE_COMMAND} "-DFILES=${web_pairs}" -DOUT=${web_assets_cc}
          -DHEADER=host/live/web_assets.h -DFUNCTION=web_asset -P ${embed_script}
  DEPENDS ${web_deps} ${embed_script}
  COMMENT "embedding the instructor page"
  VERBATIM)
list(APPEND host_sources ${web_assets_cc})

# The report's chart libraries (Vega, Vega-Lite, vega-embed from npm, pinned by
# host/report/web/package-lock.json) and its own stylesheet and script, embedded the same way
# and inlined into every report.html (docs/report.md).
set(report_src ${CMAKE_CURRENT_SOURCE_DIR}/report/web)
set(report_npm ${CMAKE_BINARY_DIR}/report_web)
set(report_libs
  "vega.min.js=${report_npm}/node_modules/vega/build/vega.min.js"
  "vega-lite.min.js=${report_npm}/node_modules/vega-lite/build/vega-lite.min.js"
  "vega-embed.min.js=${report_npm}/node_modules/vega-embed/build/vega-embed.min.js")
set(report_stamp ${report_npm}/npm-ci.stamp)
gazeflow_npm_ci(${report_src} ${report_npm} ${report_stamp} "the report's chart libraries")
set(report_pairs ${report_libs} "report.css=${report_src}/report.css" "report.js=${report_src}/report.js"
                 "package.json=${report_src}/package.json")
set(report_assets_cc ${CMAKE_CURRENT_BINARY_DIR}/report_assets.cc)
add_custom_command(
  OUTPUT ${report_assets_cc}
  COMMAND ${CMAKE_COMMAND} "-DFILES=${report_pairs}" -DOUT=${report_assets_cc}
          -DHEADER=host/report/report_assets.h -DFUNCTION=report_asset -P ${embed_script}
  DEPENDS ${report_stamp} ${report_src}/report.css ${report_src}/report.js
          ${report_src}/package.json ${embed_script}
  COMMENT "embedding the report's chart libraries"
  VERBATIM)
list(APPEND host_sources ${report_assets_cc})

add_library(gazeflow_host STATIC ${host_sources})
target_link_libraries(gazeflow_host
  PUBLIC gazeflow_graph gazeflow_engine gazeflow_kernels
         opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio opencv_calib3d
         opencv_objdetect TBB::tbb PNG::PNG PkgConfig::MOSQUITTO
         nlohmann_json::nlohmann_json CLI11::CLI11
  PRIVATE ${HTTPLIB_LIBRARY} PkgConfig::XXHASH)

file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cc)
add_executable(gazeflow main.cc ${cli_sources})
target_link_libraries(gazeflow PRIVATE gazeflow_host)
set_target_properties(gazeflow PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# The Python module (host/python, docs/python.md): _gazeflow (pybind11) and the package around
# it in build/python/gazeflow, for Debian's python3 (python3-numpy, python3-pandas); the
# static libraries above are position-independent for it (CMAKE_POSITION_INDEPENDENT_CODE).
if(GAZEFLOW_BUILD_PYTHON)
  find_package(pybind11 CONFIG REQUIRED)
  set(py_pkg ${CMAKE_BINARY_DIR}/python/gazeflow)
  pybind11_add_module(_gazeflow ${CMAKE_CURRENT_SOURCE_DIR}/python/module.cc)
  target_link_libraries(_gazeflow PRIVATE gazeflow_host)
  set_target_properties(_gazeflow PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${py_pkg})
  # The package's Python part, copied whenever it changes (not only when _gazeflow relinks).
  add_custom_command(OUTPUT ${py_pkg}/__init__.py
    COMMAND ${CMAKE_COMMAND} -E copy
            ${CMAKE_CURRENT_SOURCE_DIR}/python/gazeflow/__init__.py ${py_pkg}/__init__.py
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/gazeflow/__init__.py
    VERBATIM)
  add_custom_target(gazeflow_python_package ALL DEPENDS ${py_pkg}/__init__.py)
  add_dependencies(_gazeflow gazeflow_python_package)
endif()
