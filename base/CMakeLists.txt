# Vocabulary types every layer uses (Status); header-only, depends on nothing.
add_library(gazeflow_base INTERFACE)
target_include_directories(gazeflow_base INTERFACE ${CMAKE_SOURCE_DIR})
