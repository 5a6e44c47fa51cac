add_library(blindnav_guidance floor_fit.cpp ground_frame.cpp route.cpp guide.cpp cue_policy.cpp obstacle_distance.cpp obstacle_depth.cpp obstacle_tracks.cpp
            map_scale.cpp)
target_link_libraries(blindnav_guidance PUBLIC blindnav_geometry blindnav_data blindnav_camera blindnav_feature Eigen3::Eigen
                      PRIVATE blindnav_solve nlohmann_json::nlohmann_json)
