# Cross build for the wearable's 64-bit ARM board (Raspberry Pi 4/5, Rockchip-class), Debian
# bookworm. `make cross` uses it; see toolchain/README.md.
#
# The target's libraries come from a sysroot of Debian's arm64 packages (`make cross-deps` makes it
# with mmdebstrap), not from multiarch :arm64 packages beside the native ones: on bookworm the
# arm64 -dev packages of Ceres, glog and OpenCV's codecs are not Multi-Arch: same, so apt would
# remove the native ones to install them (checked with `apt-get -s`, 2026-12-25).
#
#   BLINDNAV_SYSROOT  the sysroot (default: build-aarch64-sysroot beside the source tree)
#   BLINDNAV_CPU      -mcpu for the target: cortex-a72 (Pi 4, the default) or cortex-a76 (Pi 5,
#                     RK3588); NEON is in every ARMv8-A baseline

set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)

set(BLINDNAV_SYSROOT "${CMAKE_CURRENT_LIST_DIR}/../build-aarch64-sysroot" CACHE PATH "arm64 sysroot")
get_filename_component(BLINDNAV_SYSROOT "${BLINDNAV_SYSROOT}" ABSOLUTE)
set(BLINDNAV_CPU "cortex-a72" CACHE STRING "target CPU (-mcpu)")
set_property(CACHE BLINDNAV_CPU PROPERTY STRINGS cortex-a53 cortex-a55 cortex-a72 cortex-a76)

set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
set(CMAKE_SYSROOT "${BLINDNAV_SYSROOT}")
set(CMAKE_CXX_FLAGS_INIT "-mcpu=${BLINDNAV_CPU}")
set(CMAKE_C_FLAGS_INIT "-mcpu=${BLINDNAV_CPU}")
# The sysroot's libraries link against each other by their Debian paths.
set(CMAKE_EXE_LINKER_FLAGS_INIT "-Wl,-rpath-link,${BLINDNAV_SYSROOT}/usr/lib/aarch64-linux-gnu -Wl,-rpath-link,${BLINDNAV_SYSROOT}/lib/aarch64-linux-gnu")
set(CMAKE_SHARED_LINKER_FLAGS_INIT "${CMAKE_EXE_LINKER_FLAGS_INIT}")

# Libraries, headers and CMake packages from the sysroot only; programs from the host.
set(CMAKE_FIND_ROOT_PATH "${BLINDNAV_SYSROOT}")
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)

# pkg-config reads the target's .pc files and prefixes their paths with the sysroot.
set(ENV{PKG_CONFIG_LIBDIR} "${BLINDNAV_SYSROOT}/usr/lib/aarch64-linux-gnu/pkgconfig:${BLINDNAV_SYSROOT}/usr/share/pkgconfig")
set(ENV{PKG_CONFIG_SYSROOT_DIR} "${BLINDNAV_SYSROOT}")
set(ENV{PKG_CONFIG_PATH} "")

# ctest runs the ARM test binaries under user-mode emulation, with the sysroot as their root.
set(CMAKE_CROSSCOMPILING_EMULATOR qemu-aarch64 -L "${BLINDNAV_SYSROOT}")
