# The algorithms: plain C++ on OpenCV/Eigen/Ceres types. No Vulkan and no TBB here.
file(GLOB_RECURSE engine_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(gazeflow_engine STATIC ${engine_sources})
target_link_libraries(gazeflow_engine
  PUBLIC gazeflow_kernels opencv_core opencv_imgproc opencv_calib3d opencv_objdetect
         opencv_features2d Eigen3::Eigen Ceres::ceres)
