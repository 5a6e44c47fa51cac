# blindnavd: the wiring of modes, stages and devices.
find_package(PkgConfig REQUIRED)
pkg_check_modules(SYSTEMD REQUIRED IMPORTED_TARGET libsystemd)
find_package(yaml-cpp REQUIRED)

add_library(blindnav_daemon config.cpp map_store.cpp state_store.cpp pipeline_stats.cpp output_stage.cpp
  mode_session.cpp daemon.cpp)
target_link_libraries(blindnav_daemon
  PUBLIC blindnav_session blindnav_camera_drivers blindnav_audio_drivers blindnav_haptic_drivers
         blindnav_button_drivers nlohmann_json::nlohmann_json
  PRIVATE blindnav_detect yaml-cpp)

add_executable(blindnavd main.cpp)
target_link_libraries(blindnavd PRIVATE blindnav_daemon CLI11::CLI11 PkgConfig::SYSTEMD)
# nlohmann/json (header-only, large) reaches most of the daemon's files through its headers; parsed
# once per target instead of once per file.
target_precompile_headers(blindnav_daemon PRIVATE <nlohmann/json.hpp> <opencv2/core.hpp> <Eigen/Core>
                          <Eigen/Geometry>)
