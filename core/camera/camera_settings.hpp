#pragma once
// Camera settings as users already have them: ORB-SLAM2 files (Camera.fx ...), ORB-SLAM3 files
// (Camera1.fx ..., Camera.type: "PinHole") and OpenCV calibration output (camera_matrix,
// distortion_coefficients, image_width, image_height). The ORBextractor.* keys of the ORB-SLAM
// forms configure feature extraction.

#include <string>

#include "core/camera/pinhole_camera.hpp"

namespace blindnav::camera {

struct OrbSettings {
    int n_features = 2000;
    double scale_factor = 1.2;
    int n_levels = 8;
    int ini_th_fast = 20;
    int min_th_fast = 7;
};

struct CameraSettings {
    PinholeCamera camera;
    double fps = 30.0;
    // Rolling shutter: seconds from reading the top row to reading the bottom row (the sensor's
    // line time times its rows; 0 for a global shutter). Key Camera.readout, our own: ORB-SLAM
    // has none.
    double readout_s = 0;
    OrbSettings orb;
    std::string source;  // the file these came from, for messages
};

// Reads and validates a settings file. Throws blindnav::Error naming the file and the key at fault.
CameraSettings load_camera_settings(const std::string& path);

// Writes settings in the ORB-SLAM2 form (the form `load_camera_settings` reads first).
void save_camera_settings(const CameraSettings& settings, const std::string& path);

// Checks values; throws blindnav::Error prefixed with `origin`.
void validate(const CameraSettings& settings, const std::string& origin);

}  // namespace blindnav::camera
