#include "core/sim/camera_effects.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace blindnav::sim {

CameraEffects::CameraEffects(const camera::PinholeCamera& camera, const EffectSettings& settings,
                             std::uint64_t seed)
    : camera_(camera), settings_(settings), seed_(seed) {
    cv::RNG rng(seed * 48271 + 5);
    phase_ = rng.uniform(0.0, 2 * CV_PI);
    noise_.create(2 * camera.height(), 2 * camera.width(), CV_16SC1);
    rng.fill(noise_, cv::RNG::NORMAL, 0, settings.noise_sigma);
}

float CameraEffects::gain(double t) const {
    // Two slow components, as auto-exposure hunting and passing light sources give.
    const double a = settings_.exposure_drift;
    return static_cast<float>(1.0 + a * (0.7 * std::sin(2 * CV_PI * t / 9.0 + phase_) +
                                         0.3 * std::sin(2 * CV_PI * t / 3.1 + 2 * phase_)));
}

void CameraEffects::apply(cv::Mat& bgr, const Eigen::Vector3d& w, std::uint64_t frame_index) {
    // Image motion at the centre during the exposure: a yaw (about camera y) moves pixels along x,
    // a pitch (about camera x) along y.
    const double dx = camera_.fx() * w.y() * settings_.exposure_s;
    const double dy = -camera_.fy() * w.x() * settings_.exposure_s;
    const double length = std::hypot(dx, dy);
    if (length >= 1.0) {
        const int half = static_cast<int>(std::ceil(length / 2));
        cv::Mat kernel = cv::Mat::zeros(2 * half + 1, 2 * half + 1, CV_32F);
        const cv::Point2d c(half, half), d(dx / 2, dy / 2);
        cv::line(kernel, c - d, c + d, cv::Scalar(1.0), 1, cv::LINE_AA);
        kernel /= cv::sum(kernel)[0];
        cv::filter2D(bgr, blurred_, -1, kernel, cv::Point(-1, -1), 0, cv::BORDER_REPLICATE);
        std::swap(bgr, blurred_);
    }
    if (settings_.noise_sigma <= 0)
        return;
    // A window of the noise table chosen per frame (hash of seed and index): the same frame always
    // gets the same noise; consecutive frames get unrelated windows.
    std::uint64_t h = (seed_ + 0x9E3779B97F4A7C15ULL) ^ (frame_index * 0xBF58476D1CE4E5B9ULL);
    h ^= h >> 31;
    const int ox = static_cast<int>(h % static_cast<std::uint64_t>(camera_.width()));
    const int oy = static_cast<int>((h >> 20) % static_cast<std::uint64_t>(camera_.height()));
    for (int y = 0; y < bgr.rows; ++y) {
        std::uint8_t* p = bgr.ptr<std::uint8_t>(y);
        const std::int16_t* n = noise_.ptr<std::int16_t>(y + oy) + ox;
        for (int x = 0; x < bgr.cols; ++x, p += 3) {
            const int v = n[x];
            p[0] = cv::saturate_cast<std::uint8_t>(p[0] + v);
            p[1] = cv::saturate_cast<std::uint8_t>(p[1] + v);
            p[2] = cv::saturate_cast<std::uint8_t>(p[2] + v);
        }
    }
}

void add_grey_jitter(cv::Mat& grey, std::uint64_t jitter, std::uint64_t frame_index) {
    CV_Assert(grey.type() == CV_8UC1);
    cv::Mat bit(grey.size(), CV_8UC1);
    cv::RNG rng(jitter * 1000003ULL + frame_index);
    rng.fill(bit, cv::RNG::UNIFORM, 0, 2);
    cv::add(grey, bit, grey);
}

}  // namespace blindnav::sim
