cmake_minimum_required(VERSION 3.25)
project(blindnav VERSION 0.1.0 LANGUAGES CXX)

# Release by default: the SLAM and renderer hot paths are useless unoptimised.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Debian's ccache, when installed, makes a rebuild of unchanged sources (a second build tree, the
# cross build after a native one of the same commit) nearly free. Not required.
find_program(BLINDNAV_CCACHE ccache)
if(BLINDNAV_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${BLINDNAV_CCACHE}")
endif()

set(BLINDNAV_SANITIZE "" CACHE STRING "Sanitizer build: address (ASan+UBSan) or thread (TSan)")
option(BLINDNAV_BUILD_TESTS "Build the tests" ON)
option(BLINDNAV_BUILD_BENCH "Build the benchmarks" ON)

add_compile_options(-Wall -Wextra -Werror -Wno-deprecated-enum-enum-conversion)
# Descriptor matching is popcount-bound: x86-64-v2 (every x86 CPU since 2009) has the instruction,
# the baseline does not. ARM64 has it in its baseline.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  add_compile_options(-march=x86-64-v2)
endif()
if(BLINDNAV_SANITIZE STREQUAL "address")
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
elseif(BLINDNAV_SANITIZE STREQUAL "thread")
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
elseif(NOT BLINDNAV_SANITIZE STREQUAL "")
  message(FATAL_ERROR "BLINDNAV_SANITIZE must be empty, address or thread")
endif()

# Every third-party dependency is a Debian package (see `make deps`).
include(cmake/OpenCVModules.cmake)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
# Abseil (libabsl-dev) for its flat hash containers: the map's point and keyframe tables are
# looked up tens of thousands of times per tracked frame (data/map.hpp).
find_package(absl REQUIRED)
find_package(ZLIB REQUIRED)  # crc32 of map files (zlib1g-dev, already under OpenCV)
include(cmake/Ceres.cmake)

include_directories(${CMAKE_SOURCE_DIR})

add_subdirectory(core)
add_subdirectory(drivers)
add_subdirectory(daemon)
add_subdirectory(tools)

if(BLINDNAV_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

# Installation on the glasses (a Debian image): binaries, the daemon's config, the systemd unit,
# the udev rules, the system user and the detector manifest (weights are fetched separately).
include(GNUInstallDirs)
install(TARGETS blindnavd blindnav RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES config/blindnavd.yaml DESTINATION /etc/blindnav)
# Units and udev rules where Debian bookworm's packages put them (absolute, whatever the prefix).
install(FILES systemd/blindnavd.service systemd/blindnav-usb@.service DESTINATION /lib/systemd/system)
install(FILES systemd/70-blindnav.rules DESTINATION /lib/udev/rules.d)
install(FILES systemd/blindnav.sysusers DESTINATION lib/sysusers.d RENAME blindnav.conf)
install(FILES models/manifest.json DESTINATION ${CMAKE_INSTALL_DATADIR}/blindnav/models)
install(PROGRAMS models/fetch_model.sh DESTINATION ${CMAKE_INSTALL_DATADIR}/blindnav/models)
include(cmake/Package.cmake)
