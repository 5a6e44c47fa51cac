blindnav_test(test_ring_buffer unit SOURCES test_ring_buffer.cpp LIBS blindnav_common)
blindnav_test(test_camera unit SOURCES test_camera_settings.cpp test_pinhole_camera.cpp LIBS blindnav_camera)
blindnav_test(test_io unit SOURCES test_image_sequence.cpp test_trajectory_io.cpp
              LIBS blindnav_io opencv_imgcodecs opencv_videoio)
blindnav_test(test_eval unit SOURCES test_alignment.cpp test_trajectory_error.cpp LIBS blindnav_eval)
blindnav_test(test_geometry unit SOURCES test_polyline.cpp LIBS blindnav_geometry)
blindnav_test(test_sim unit SOURCES test_renderer.cpp test_walker.cpp test_scene_spec.cpp
              LIBS blindnav_sim opencv_imgproc opencv_calib3d opencv_features2d)
blindnav_test(test_map_file unit SOURCES test_map_file.cpp ../support/map_fixture.cpp LIBS blindnav_mapfile ZLIB::ZLIB)
blindnav_test(test_slam_geometry unit SOURCES test_slam_geometry.cpp LIBS blindnav_solve blindnav_optimize)
blindnav_test(test_orb_extractor unit SOURCES test_orb_extractor.cpp LIBS blindnav_feature opencv_imgproc opencv_features2d)
blindnav_test(test_detect_decoders unit SOURCES test_detect_decoders.cpp LIBS blindnav_detect)
