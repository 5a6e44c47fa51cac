add_library(blindnav_eval association.cpp alignment.cpp trajectory_error.cpp top_view_plot.cpp)
target_link_libraries(blindnav_eval PUBLIC blindnav_io blindnav_common Eigen3::Eigen
                      PRIVATE opencv_core opencv_imgproc)
