add_library(blindnav_geometry polyline.cpp)
target_link_libraries(blindnav_geometry PUBLIC Eigen3::Eigen)
