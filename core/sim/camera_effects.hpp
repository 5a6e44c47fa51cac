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

}  // namespace blindnav::sim
