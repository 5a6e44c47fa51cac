# The synthetic-route simulator: world, renderer, walker, labels and the TUM folder writer.
find_package(yaml-cpp REQUIRED)
add_library(blindnav_sim
  texture.cpp materials.cpp cutouts.cpp world.cpp renderer.cpp route.cpp world_builder.cpp scene_spec.cpp
  walker.cpp camera_effects.cpp simulation.cpp sequence_writer.cpp preset.cpp)
target_link_libraries(blindnav_sim
  PUBLIC blindnav_camera blindnav_geometry blindnav_common Threads::Threads Eigen3::Eigen opencv_core
  PRIVATE blindnav_io opencv_imgproc nlohmann_json::nlohmann_json yaml-cpp)
