# Compiles through ccache where it is installed and its cache directory is writable
# (GAZEFLOW_CCACHE=OFF turns it off). CI builds a clean clone three times (Release, ASan,
# fuzzers); with the cache, sources unchanged since the last run are not compiled again.
# base_dir makes the cache independent of where the clone lies; with it, ccache rewrites
# absolute paths below the clone into relative ones, and hash_dir=false keeps the working
# directory out of the hash of builds with debug info (the ASan and fuzz builds' -g).
option(GAZEFLOW_CCACHE "Compile through ccache when it is installed" ON)
if(GAZEFLOW_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  find_program(CCACHE_PROGRAM ccache)
  if(CCACHE_PROGRAM)
    execute_process(COMMAND ${CCACHE_PROGRAM} --get-config=cache_dir
                    OUTPUT_VARIABLE _ccache_dir OUTPUT_STRIP_TRAILING_WHITESPACE
                    RESULT_VARIABLE _ccache_rc)
    if(_ccache_rc EQUAL 0 AND _ccache_dir)
      execute_process(COMMAND ${CMAKE_COMMAND} -E make_directory ${_ccache_dir}
                      RESULT_VARIABLE _ccache_rc)
    endif()
    if(_ccache_rc EQUAL 0 AND _ccache_dir)
      execute_process(COMMAND ${CMAKE_COMMAND} -E touch ${_ccache_dir}/.gazeflow-writable
                      RESULT_VARIABLE _ccache_rc ERROR_QUIET)
    endif()
    if(_ccache_rc EQUAL 0 AND _ccache_dir)
      get_filename_component(_ccache_base ${CMAKE_CURRENT_LIST_DIR}/.. ABSOLUTE)
      set(CMAKE_CXX_COMPILER_LAUNCHER ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${_ccache_base}
          CCACHE_NOHASHDIR=1 ${CCACHE_PROGRAM})
      message(STATUS "ccache: ${CCACHE_PROGRAM} (cache ${_ccache_dir})")
    else()
      message(STATUS "ccache: installed, but its cache directory is not writable: not used")
    endif()
  endif()
endif()
