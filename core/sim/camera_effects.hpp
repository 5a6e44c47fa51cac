#pragma once
// What a real camera adds to the ideal image: exposure that drifts, motion blur from head rotation
// during the exposure, and sensor noise. Deterministic for a seed.

#include <cstdint>

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

#include "core/camera/pinhole_camera.hpp"

namespace blindnav::sim {

struct EffectSettings {
    double exposure_s = 0.008;     // shutter time for motion blur
    double noise_sigma = 2.0;      // grey levels
    double exposure_drift = 0.08;  // relative amplitude of the slow gain change
};

class CameraEffects {
  public:
    CameraEffects(const camera::PinholeCamera& camera, const EffectSettings& settings, std::uint64_t seed);

    // Brightness gain for the frame at time t (the renderer applies it).
    float gain(double t) const;
    // Blur along the image motion of a rotation (camera frame, rad/s), then add noise, in place.
    void apply(cv::Mat& bgr, const Eigen::Vector3d& angular_velocity, std::uint64_t frame_index);

  private:
    camera::PinholeCamera camera_;
    EffectSettings settings_;
    std::uint64_t seed_;
    double phase_;
    cv::Mat noise_;    // CV_16SC1 table, twice the image size; each frame uses a shifted window
    cv::Mat blurred_;  // scratch
};

// One grey level added to a pseudo-random half of the pixels of an 8-bit grey image (saturating),
// drawn from `jitter` and `frame_index`: far below the sensor noise, yet a rounding difference of
// this size moved a synthetic map by 2.4x. `blindnav eval routes --grey-jitter` uses it to show how
// much of one run's ATE is luck.
void add_grey_jitter(cv::Mat& grey, std::uint64_t jitter, std::uint64_t frame_index);

}  // namespace blindnav::sim
