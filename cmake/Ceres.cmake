# Ceres (Debian's libceres-dev) solves bundle adjustment: a proven solver with robust losses and
# Schur complements.
find_package(Ceres REQUIRED)

# Debian's CeresTargets.cmake names BLAS and LAPACK by their absolute paths on the machine that
# built the package (/usr/lib/aarch64-linux-gnu/liblapack.so). Cross-compiled, those paths are
# in the sysroot.
if(CMAKE_CROSSCOMPILING AND CMAKE_SYSROOT)
  get_target_property(links Ceres::ceres INTERFACE_LINK_LIBRARIES)
  set(in_sysroot)
  foreach(link IN LISTS links)
    if(IS_ABSOLUTE "${link}" AND NOT link MATCHES "^${CMAKE_SYSROOT}")
      set(link "${CMAKE_SYSROOT}${link}")
    endif()
    list(APPEND in_sysroot "${link}")
  endforeach()
  set_target_properties(Ceres::ceres PROPERTIES INTERFACE_LINK_LIBRARIES "${in_sysroot}")
endif()
