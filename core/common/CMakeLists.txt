add_library(blindnav_common INTERFACE)
target_link_libraries(blindnav_common INTERFACE opencv_core Eigen3::Eigen Threads::Threads)
