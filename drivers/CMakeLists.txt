# Thin adapters to devices, each behind an interface; `core` never sees them.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ALSA REQUIRED IMPORTED_TARGET alsa)
pkg_check_modules(GPIOD REQUIRED IMPORTED_TARGET libgpiod)
pkg_check_modules(HIDAPI REQUIRED IMPORTED_TARGET hidapi-hidraw)
pkg_check_modules(ESPEAK REQUIRED IMPORTED_TARGET espeak-ng)

add_library(blindnav_camera_drivers camera/pixel_format.cpp camera/v4l2_camera.cpp camera/replay_source.cpp
  camera/reconnecting_camera.cpp)
target_link_libraries(blindnav_camera_drivers PUBLIC blindnav_io opencv_core PRIVATE opencv_imgproc)

add_library(blindnav_audio_drivers audio/earcons.cpp audio/speech.cpp audio/alsa_output.cpp audio/audio_player.cpp)
target_link_libraries(blindnav_audio_drivers PUBLIC blindnav_common Threads::Threads PRIVATE PkgConfig::ALSA PkgConfig::ESPEAK)

add_library(blindnav_haptic_drivers haptics/output_lines.cpp haptics/gpiod_lines.cpp haptics/haptic_player.cpp)
target_link_libraries(blindnav_haptic_drivers PUBLIC Threads::Threads PRIVATE PkgConfig::GPIOD)

add_library(blindnav_button_drivers buttons/gestures.cpp buttons/hid_buttons.cpp buttons/control_socket.cpp)
target_link_libraries(blindnav_button_drivers PUBLIC Threads::Threads PRIVATE blindnav_common PkgConfig::HIDAPI)
