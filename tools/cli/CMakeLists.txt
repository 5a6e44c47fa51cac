# `blindnav`: the offline tools (evaluation, synthetic scenes; later record/verify/navigate).
add_executable(blindnav main.cpp eval_command.cpp sim_command.cpp record_command.cpp verify_command.cpp navigate_command.cpp)
target_link_libraries(blindnav PRIVATE blindnav_eval blindnav_io blindnav_sim blindnav_slam blindnav_mapfile blindnav_place blindnav_guidance CLI11::CLI11 nlohmann_json::nlohmann_json)
