#pragma once
// What every SLAM stage needs to know about the camera and the feature pyramid.

#include <vector>

#include "core/camera/camera_settings.hpp"
#include "core/camera/image_model.hpp"
#include "core/camera/pinhole_camera.hpp"
#include "core/camera/rolling_shutter.hpp"
#include "core/feature/orb_extractor.hpp"

namespace blindnav::slam {

struct SlamContext {
    camera::PinholeCamera camera;  // ideal pinhole: features are undistorted before use
    // Features of a rolling-shutter camera are moved to where the middle row would have seen them
    // (Frame::as_read keeps where they were read): see correct_rolling_shutter.
    camera::RollingShutter shutter;
    // The image as read (lens and shutter) against the ideal pixels: for work on the image itself.
    camera::ImageModel image;
    int width = 0, height = 0;
    double scale_factor = 1.2;
    std::vector<double> level_scales;  // scale of each pyramid level
    std::vector<double> level_sigma2;  // its pixel noise variance
    // Pixel sigma of an aligned keyframe observation (Keyframe::refined) relative to a detected
    // corner's; adjustments weigh observations by it. See RecorderOptions::aligned_observation_sigma.
    double aligned_sigma = 1.0;
    // Observations of a point from directions within this angle (degrees) of each other share one
    // observation's weight in adjustments: a car creeping forward or a walker pausing makes many
    // keyframes that see a point alike, with alike errors, and counted as independent they outvote
    // the views that carry the parallax. 0 counts each observation fully. See
    // RecorderOptions::shared_view_deg.
    double shared_view_deg = 0.0;
    int levels() const { return static_cast<int>(level_scales.size()); }
};

// The context for a camera and the extractor that feeds it (features are undistorted, so the
// context's camera is the ideal pinhole of the same intrinsics).
inline SlamContext make_slam_context(const camera::CameraSettings& settings,
                                     const feature::OrbExtractor& extractor) {
    SlamContext c;
    const camera::PinholeCamera& cam = settings.camera;
    c.camera = camera::PinholeCamera(cam.fx(), cam.fy(), cam.cx(), cam.cy(), cam.width(), cam.height());
    c.width = cam.width();
    c.height = cam.height();
    c.shutter = camera::RollingShutter(settings.readout_s, cam.height());
    c.image = camera::ImageModel(cam, c.shutter);
    c.scale_factor = extractor.scale_factor();
    c.level_scales = extractor.scales();
    c.level_sigma2 = extractor.sigma2();
    return c;
}

}  // namespace blindnav::slam
