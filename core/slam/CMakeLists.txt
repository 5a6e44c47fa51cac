add_library(blindnav_slam frame.cpp readout_correction.cpp map_merger.cpp frame_refinement.cpp map_tracking.cpp localizer.cpp map_initializer.cpp map_maintenance.cpp tracker.cpp tracker_start.cpp local_mapper.cpp loop_closer.cpp recorder.cpp frame_slack.cpp observation_aligner.cpp aligned_error_model.cpp final_adjustment.cpp eye_height.cpp local_eye_height.cpp)
target_link_libraries(blindnav_slam
  PUBLIC blindnav_data blindnav_feature blindnav_camera blindnav_common blindnav_place
  PRIVATE blindnav_guidance absl::flat_hash_set blindnav_match blindnav_solve blindnav_optimize opencv_imgproc opencv_calib3d)
