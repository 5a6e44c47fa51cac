add_library(blindnav_guidance ground_frame.cpp route.cpp guide.cpp cue_policy.cpp obstacle_distance.cpp map_scale.cpp)
target_link_libraries(blindnav_guidance PUBLIC blindnav_geometry blindnav_data blindnav_camera Eigen3::Eigen
                      PRIVATE nlohmann_json::nlohmann_json)
