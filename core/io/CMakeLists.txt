add_library(blindnav_io image_sequence.cpp trajectory_io.cpp text_lines.cpp)
target_link_libraries(blindnav_io PUBLIC blindnav_common Eigen3::Eigen opencv_core
                      PRIVATE opencv_imgcodecs opencv_imgproc opencv_videoio)
