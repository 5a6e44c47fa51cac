add_library(blindnav_match matcher.cpp epipolar_candidates.cpp patch_alignment.cpp)
target_link_libraries(blindnav_match PUBLIC blindnav_data blindnav_feature Eigen3::Eigen)
