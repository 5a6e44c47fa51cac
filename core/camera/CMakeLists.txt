add_library(blindnav_camera pinhole_camera.cpp camera_settings.cpp rolling_shutter.cpp image_model.cpp)
target_link_libraries(blindnav_camera PUBLIC blindnav_common Eigen3::Eigen opencv_core)
