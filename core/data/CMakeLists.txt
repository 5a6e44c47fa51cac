add_library(blindnav_data keyframe.cpp map_point.cpp map.cpp)
target_link_libraries(blindnav_data PUBLIC blindnav_feature blindnav_common Eigen3::Eigen absl::flat_hash_map)
