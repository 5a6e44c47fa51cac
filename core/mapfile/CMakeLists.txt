add_library(blindnav_mapfile map_file.cpp byte_stream.cpp)
target_link_libraries(blindnav_mapfile PUBLIC blindnav_data blindnav_camera PRIVATE ZLIB::ZLIB)
