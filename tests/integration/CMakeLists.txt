# Integration tests run the `blindnav` executable the way a user does.
blindnav_test(test_cli_eval integration SOURCES test_cli_eval.cpp LIBS blindnav_io nlohmann_json::nlohmann_json)
target_compile_definitions(test_cli_eval PRIVATE BLINDNAV_EXE="$<TARGET_FILE:blindnav>")
add_dependencies(test_cli_eval blindnav)
blindnav_test(test_cli_sim integration SOURCES test_cli_sim.cpp
              LIBS blindnav_io blindnav_camera nlohmann_json::nlohmann_json opencv_imgcodecs)
target_compile_definitions(test_cli_sim PRIVATE BLINDNAV_EXE="$<TARGET_FILE:blindnav>")
add_dependencies(test_cli_sim blindnav)
