#pragma once
// What every SLAM stage needs to know about the camera and the feature pyramid.

#include <vector>

#include "core/camera/pinhole_camera.hpp"

namespace blindnav::slam {

struct SlamContext {
    camera::PinholeCamera camera;   // ideal pinhole: features are undistorted before use
    int width = 0, height = 0;
    double scale_factor = 1.2;
    std::vector<double> level_scales;  // scale of each pyramid level
    std::vector<double> level_sigma2;  // its pixel noise variance
    int levels() const { return static_cast<int>(level_scales.size()); }
};

}  // namespace blindnav::slam
