#pragma once
// The SLAM context that goes with the fixture map (map_fixture.hpp): its ideal pinhole camera and
// an 8-level pyramid at scale 1.2, for tests that prepare adjustments or measure residuals on it.

#include <cmath>

#include "core/slam/slam_context.hpp"

namespace blindnav::test {

inline slam::SlamContext fixture_slam_context() {
    slam::SlamContext c;
    c.camera = camera::PinholeCamera(525, 525, 319.5, 239.5, 640, 480);
    c.width = 640;
    c.height = 480;
    for (int l = 0; l < 8; ++l) {
        c.level_scales.push_back(std::pow(1.2, l));
        c.level_sigma2.push_back(std::pow(1.2, 2 * l));
    }
    return c;
}

}  // namespace blindnav::test
