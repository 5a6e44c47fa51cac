# Integration tests run the `blindnav` executable the way a user does.
blindnav_test(test_cli_eval integration SOURCES test_cli_eval.cpp LIBS blindnav_io nlohmann_json::nlohmann_json opencv_imgcodecs)
target_compile_definitions(test_cli_eval PRIVATE BLINDNAV_EXE="$<TARGET_FILE:blindnav>")
add_dependencies(test_cli_eval blindnav)
blindnav_test(test_cli_sim integration SOURCES test_cli_sim.cpp
              LIBS blindnav_io blindnav_camera nlohmann_json::nlohmann_json opencv_imgcodecs)
target_compile_definitions(test_cli_sim PRIVATE BLINDNAV_EXE="$<TARGET_FILE:blindnav>")
add_dependencies(test_cli_sim blindnav)
# The map file fuzzer (clang-14 libFuzzer), bounded to 30 s; skipped when clang is not installed.
add_test(NAME fuzz_map_file COMMAND ${CMAKE_SOURCE_DIR}/tests/fuzz/run_fuzz.sh ${CMAKE_BINARY_DIR}/fuzz 30)
set_tests_properties(fuzz_map_file PROPERTIES LABELS integration SKIP_RETURN_CODE 77 TIMEOUT 600)
blindnav_test(test_slam_record integration SERIAL "SlamRecord.Threaded*" MAKES_ROUTE_MAPS "Routes/SyntheticRoute.*"
              SOURCES test_slam_record.cpp
              LIBS blindnav_test_routes blindnav_slam blindnav_sim blindnav_eval blindnav_io blindnav_mapfile
                   opencv_imgproc)
blindnav_test(test_localize integration WHOLE ROUTE_MAPS SOURCES test_localize.cpp
              LIBS blindnav_test_routes blindnav_slam blindnav_sim blindnav_eval blindnav_io blindnav_mapfile blindnav_place blindnav_guidance
                   blindnav_session opencv_imgproc)
blindnav_test(test_cli_record_verify integration WHOLE SOURCES test_cli_record_verify.cpp LIBS nlohmann_json::nlohmann_json Eigen3::Eigen)
target_compile_definitions(test_cli_record_verify PRIVATE BLINDNAV_EXE="$<TARGET_FILE:blindnav>")
add_dependencies(test_cli_record_verify blindnav)
blindnav_test(test_guidance_routes integration SOURCES test_guidance_routes.cpp ../support/guidance_score.cpp
              LIBS blindnav_guidance blindnav_sim)
blindnav_test(test_localize_routes integration ROUTE_MAPS
              SOURCES test_localize_routes.cpp ../support/guidance_score.cpp
              LIBS blindnav_test_routes blindnav_slam blindnav_sim blindnav_eval blindnav_io blindnav_place blindnav_guidance
                   opencv_imgproc)
blindnav_test(test_detector_models integration SOURCES test_detector_models.cpp LIBS blindnav_detect opencv_imgcodecs)
target_compile_definitions(test_detector_models PRIVATE BLINDNAV_MANIFEST="${CMAKE_SOURCE_DIR}/models/manifest.json")
blindnav_test(test_obstacles integration ROUTE_MAPS SOURCES test_obstacles.cpp
              LIBS blindnav_test_routes blindnav_session blindnav_slam blindnav_sim blindnav_detect blindnav_place blindnav_mapfile
                   blindnav_guidance opencv_imgproc)
target_compile_definitions(test_obstacles PRIVATE BLINDNAV_MANIFEST="${CMAKE_SOURCE_DIR}/models/manifest.json")
blindnav_test(test_cli_detect integration SOURCES test_cli_detect.cpp LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(test_cli_detect PRIVATE BLINDNAV_EXE="$<TARGET_FILE:blindnav>")
add_dependencies(test_cli_detect blindnav)
blindnav_test(test_daemon_e2e integration WHOLE SERIAL ALONE SOURCES test_daemon_e2e.cpp
              LIBS blindnav_button_drivers blindnav_mapfile nlohmann_json::nlohmann_json)
target_compile_definitions(test_daemon_e2e PRIVATE BLINDNAV_EXE="$<TARGET_FILE:blindnav>"
                           BLINDNAVD_EXE="$<TARGET_FILE:blindnavd>")
add_dependencies(test_daemon_e2e blindnav blindnavd)
add_test(NAME systemd_unit COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_systemd_unit.sh ${CMAKE_SOURCE_DIR})
set_tests_properties(systemd_unit PROPERTIES LABELS integration SKIP_RETURN_CODE 77)
blindnav_test(test_linked_libraries integration SOURCES test_linked_libraries.cpp LIBS blindnav_common)
target_compile_definitions(test_linked_libraries PRIVATE BLINDNAV_EXE="$<TARGET_FILE:blindnav>"
                           BLINDNAVD_EXE="$<TARGET_FILE:blindnavd>")
add_dependencies(test_linked_libraries blindnav blindnavd)
blindnav_test(test_slam_recovery integration SOURCES test_slam_recovery.cpp
              LIBS blindnav_slam blindnav_eval blindnav_io blindnav_camera)
blindnav_test(test_route_gap integration SOURCES test_route_gap.cpp
              LIBS blindnav_test_routes blindnav_session blindnav_slam blindnav_sim blindnav_eval blindnav_place
                   blindnav_mapfile blindnav_guidance opencv_imgproc)
blindnav_test(test_rolling_shutter_route integration SOURCES test_rolling_shutter_route.cpp
              LIBS blindnav_test_routes blindnav_slam blindnav_sim blindnav_eval blindnav_mapfile)
blindnav_test(test_walk_start integration SOURCES test_walk_start.cpp
              LIBS blindnav_test_routes blindnav_session blindnav_slam blindnav_sim blindnav_eval opencv_imgproc)
blindnav_test(test_closed_loop integration ROUTE_MAPS SOURCES test_closed_loop.cpp
              LIBS blindnav_test_routes blindnav_trial blindnav_session blindnav_sim blindnav_mapfile)
