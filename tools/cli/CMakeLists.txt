# `blindnav`: the offline tools (sim, record, verify, navigate, scale, detect, eval, control).
add_executable(blindnav main.cpp eval_command.cpp eval_routes_command.cpp eval_sequences_command.cpp truth_check.cpp sim_command.cpp record_command.cpp verify_command.cpp navigate_command.cpp detect_command.cpp control_command.cpp scale_command.cpp trial_command.cpp)
target_link_libraries(blindnav PRIVATE blindnav_optimize blindnav_eval blindnav_io blindnav_sim blindnav_slam blindnav_mapfile blindnav_place blindnav_guidance blindnav_detect blindnav_session blindnav_trial blindnav_button_drivers CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(blindnav PRIVATE BLINDNAV_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# Each command's file parses CLI11 and nlohmann/json, both header-only and large (about 9 of a
# file's 25 s to compile at -O3); parsed once here instead.
target_precompile_headers(blindnav PRIVATE <CLI/CLI.hpp> <nlohmann/json.hpp> <Eigen/Core> <Eigen/Geometry>
                          <opencv2/core.hpp> <iostream> <string> <vector>)
