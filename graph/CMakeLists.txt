# TBB flow-graph wiring of engine stages and kernels: sessions, batching, ordering.
file(GLOB_RECURSE graph_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
if(graph_sources)
  add_library(gazeflow_graph STATIC ${graph_sources})
  target_link_libraries(gazeflow_graph PUBLIC gazeflow_engine gazeflow_kernels TBB::tbb)
else()
  add_library(gazeflow_graph INTERFACE)
  target_link_libraries(gazeflow_graph INTERFACE gazeflow_engine gazeflow_kernels TBB::tbb)
endif()
