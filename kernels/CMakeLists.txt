# Data-parallel primitives: one interface each, a CPU backend (*_cpu.cc) and a Vulkan
# backend (vk/). make_kernel_set() picks one at run time.
file(GLOB kernel_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
file(GLOB vk_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/vk/*.cc)
add_library(gazeflow_kernels STATIC ${kernel_sources} ${vk_sources})
target_link_libraries(gazeflow_kernels
  PUBLIC gazeflow_base opencv_core opencv_imgproc
  PRIVATE gazeflow_shaders Vulkan::Vulkan TBB::tbb)
# The probe cache is keyed on the version: a new build measures again.
target_compile_definitions(gazeflow_kernels PRIVATE GAZEFLOW_VERSION="${PROJECT_VERSION}")
# The CPU kernels are the hot path on every machine without a GPU.
target_compile_options(gazeflow_kernels PRIVATE -O3)
