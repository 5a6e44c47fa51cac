#pragma once
// What a real camera adds to the ideal image: exposure that drifts (and, with auto-exposure, steps),
// motion blur from head rotation during the exposure, a rolling shutter's readout, vignetting,
// sensor noise, and what comes between the lens and the world (a hand, a passer-by).
// Deterministic for a seed.

#include <cstdint>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

#include "core/camera/pinhole_camera.hpp"

namespace blindnav::sim {

struct EffectSettings {
    double exposure_s = 0.008;     // shutter time for motion blur
    double noise_sigma = 2.0;      // grey levels
    double exposure_drift = 0.08;  // relative amplitude of the slow gain change
    // Auto-exposure: the gain steps by up to this share (either way) every exposure_step_every_s
    // on average, settling over exposure_settle_s, as a camera does passing from shade to light.
    double exposure_step = 0;
    double exposure_step_every_s = 3;
    double exposure_settle_s = 0.15;
    double vignetting = 0;         // darkening at the image corners, share of the brightness
    double rolling_shutter_s = 0;  // readout time, top row to bottom row (0: global shutter)
    // Each pass: a hand over the lens for this long, and a passer-by filling half of the view for
    // this long, once each at a time drawn from the seed (0: never).
    double hand_over_lens_s = 0;
    double passer_by_s = 0;
};

// Something between the lens and the world for a while.
struct Occlusion {
    enum class Kind { hand, passer_by };
    Kind kind = Kind::hand;
    double from_s = 0, seconds = 0;
    bool from_left = true;  // the passer-by's side
    bool covers(double t) const { return t >= from_s && t < from_s + seconds; }
};

class CameraEffects {
  public:
    CameraEffects(const camera::PinholeCamera& camera, const EffectSettings& settings, std::uint64_t seed);

    // Draws the auto-exposure steps and the occlusions of a pass of `duration` seconds.
    void plan_pass(double duration);
    const std::vector<Occlusion>& occlusions() const { return occlusions_; }

    // Brightness gain for the frame at time t (the renderer applies it).
    float gain(double t) const;
    // Blur along the image motion of a rotation (camera frame, rad/s), the rolling shutter's skew
    // of the same rotation, occlusions at time t, vignetting, then noise, in place.
    void apply(cv::Mat& bgr, const Eigen::Vector3d& angular_velocity, std::uint64_t frame_index,
               double t = 0);

    const EffectSettings& settings() const { return settings_; }

  private:
    void apply_rolling_shutter(cv::Mat& bgr, const Eigen::Vector3d& angular_velocity);
    void apply_occlusion(cv::Mat& bgr, const Occlusion& o, double t);

    camera::PinholeCamera camera_;
    EffectSettings settings_;
    std::uint64_t seed_;
    double phase_;
    std::vector<std::pair<double, double>> exposure_steps_;  // time, new relative gain
    std::vector<Occlusion> occlusions_;
    cv::Mat vignette_;  // CV_32FC3 brightness factors (empty: none)
    cv::Mat coat_;      // CV_8UC3 low-detail texture of a passer-by's coat, twice the image width
    cv::Mat noise_;     // CV_16SC1 table, twice the image size; each frame uses a shifted window
    cv::Mat blurred_;   // scratch
};

// One grey level added to a pseudo-random half of the pixels of an 8-bit grey image (saturating),
// drawn from `jitter` and `frame_index`: far below the sensor noise, yet a rounding difference of
// this size moved a synthetic map by 2.4x. `blindnav eval routes --grey-jitter` uses it to show how
// much of one run's ATE is luck.
void add_grey_jitter(cv::Mat& grey, std::uint64_t jitter, std::uint64_t frame_index);

}  // namespace blindnav::sim
