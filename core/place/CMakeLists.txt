add_library(blindnav_place vocabulary.cpp keyframe_database.cpp map_places.cpp)
target_link_libraries(blindnav_place PUBLIC blindnav_feature blindnav_data PRIVATE blindnav_mapfile Threads::Threads)
