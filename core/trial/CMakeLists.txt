# Closed-loop trials: a simulated blind walker guided only by what the navigate session says.
add_library(blindnav_trial cue_understanding.cpp blind_walker.cpp footprints.cpp closed_loop.cpp)
target_link_libraries(blindnav_trial
  PUBLIC blindnav_session blindnav_sim blindnav_guidance Eigen3::Eigen
  PRIVATE blindnav_eval blindnav_geometry opencv_imgproc)
