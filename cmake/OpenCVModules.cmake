# Imported targets opencv_<module> for the OpenCV modules the project uses.
#
# Debian ships OpenCVConfig.cmake only in the libopencv-dev meta package, which pulls in every
# module (VTK, Qt, contrib: ~45 packages). We install just the module -dev packages we link and
# find their libraries here; a full OpenCV install is used as is when present.
set(BLINDNAV_OPENCV_MODULES core imgproc imgcodecs videoio features2d calib3d dnn flann)

find_package(OpenCV 4 QUIET)
if(OpenCV_FOUND)
  message(STATUS "OpenCV ${OpenCV_VERSION} (package config)")
  return()
endif()

find_path(BLINDNAV_OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
foreach(module IN LISTS BLINDNAV_OPENCV_MODULES)
  find_library(BLINDNAV_OPENCV_${module}_LIBRARY opencv_${module})
  if(BLINDNAV_OPENCV_${module}_LIBRARY AND EXISTS "${BLINDNAV_OPENCV_INCLUDE_DIR}/opencv2/${module}.hpp")
    add_library(opencv_${module} SHARED IMPORTED GLOBAL)
    set_target_properties(opencv_${module} PROPERTIES
      IMPORTED_LOCATION "${BLINDNAV_OPENCV_${module}_LIBRARY}"
      INTERFACE_INCLUDE_DIRECTORIES "${BLINDNAV_OPENCV_INCLUDE_DIR}")
  endif()
endforeach()
foreach(module core imgproc imgcodecs videoio)
  if(NOT TARGET opencv_${module})
    message(FATAL_ERROR "OpenCV module ${module} not found: run `make deps`")
  endif()
endforeach()
message(STATUS "OpenCV modules from ${BLINDNAV_OPENCV_INCLUDE_DIR}")
