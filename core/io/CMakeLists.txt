# PNG and JPEG through libpng and libjpeg-turbo; OpenCV's imgcodecs and videoio only through the
# plugin below, which nothing links (image_file.hpp says why).
find_package(PNG REQUIRED)
find_package(JPEG REQUIRED)
add_library(blindnav_io image_sequence.cpp image_file.cpp png_codec.cpp jpeg_codec.cpp opencv_media.cpp
            trajectory_io.cpp text_lines.cpp)
target_link_libraries(blindnav_io PUBLIC blindnav_common Eigen3::Eigen opencv_core
                      PRIVATE opencv_imgproc PNG::PNG JPEG::JPEG ${CMAKE_DL_LIBS})

add_library(blindnav_opencv_media MODULE plugin/opencv_media_plugin.cpp)
target_link_libraries(blindnav_opencv_media PRIVATE opencv_core opencv_imgcodecs opencv_videoio)
set_target_properties(blindnav_opencv_media PROPERTIES PREFIX "lib" CXX_VISIBILITY_PRESET hidden)
include(GNUInstallDirs)
set(BLINDNAV_MEDIA_PLUGIN_DIR ${CMAKE_INSTALL_FULL_LIBDIR}/blindnav)
# Installed, the plugin is found from the executable's folder (whatever the prefix); run from the
# build tree, at its path there.
file(RELATIVE_PATH BLINDNAV_MEDIA_PLUGIN_FROM_BINDIR ${CMAKE_INSTALL_FULL_BINDIR}
     ${BLINDNAV_MEDIA_PLUGIN_DIR}/libblindnav_opencv_media.so)
target_compile_definitions(blindnav_io PRIVATE
  BLINDNAV_MEDIA_PLUGIN_FROM_BINDIR="${BLINDNAV_MEDIA_PLUGIN_FROM_BINDIR}"
  BLINDNAV_MEDIA_PLUGIN_BUILT="$<TARGET_FILE:blindnav_opencv_media>")
# Whatever links blindnav_io can load the plugin from the build tree.
add_dependencies(blindnav_io blindnav_opencv_media)
install(TARGETS blindnav_opencv_media LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/blindnav)
