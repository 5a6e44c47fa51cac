#include "core/sim/camera_effects.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>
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
    if (settings.vignetting > 0) {
        // Falling off with the square and the fourth power of the distance from the centre, as
        // a lens's cos^4 law does, to 1 - vignetting in the corners.
        vignette_.create(camera.height(), camera.width(), CV_32FC3);
        const double corner2 = camera.cx() * camera.cx() + camera.cy() * camera.cy();
        for (int y = 0; y < camera.height(); ++y) {
            auto* row = vignette_.ptr<cv::Vec3f>(y);
            for (int x = 0; x < camera.width(); ++x) {
                const double r2 =
                    ((x - camera.cx()) * (x - camera.cx()) + (y - camera.cy()) * (y - camera.cy())) / corner2;
                const auto f = static_cast<float>(1.0 - settings.vignetting * (0.6 * r2 + 0.4 * r2 * r2));
                row[x] = cv::Vec3f(f, f, f);
            }
        }
    }
    if (settings.passer_by_s > 0) {
        // A coat seen from a hand's breadth away, out of focus: dark, a few broad folds.
        cv::Mat small(camera.height() / 16 + 1, camera.width() / 8 + 1, CV_8UC3);
        rng.fill(small, cv::RNG::UNIFORM, cv::Scalar(30, 30, 35), cv::Scalar(70, 65, 80));
        cv::resize(small, coat_, cv::Size(2 * camera.width(), camera.height()), 0, 0, cv::INTER_CUBIC);
        cv::GaussianBlur(coat_, coat_, cv::Size(0, 0), 6);
    }
}

void CameraEffects::plan_pass(double duration) {
    cv::RNG rng(seed_ * 69069 + 3);
    exposure_steps_.clear();
    occlusions_.clear();
    if (settings_.exposure_step > 0 && settings_.exposure_step_every_s > 0) {
        double level = 1.0;
        for (double t = rng.uniform(0.5, 1.5) * settings_.exposure_step_every_s; t < duration;
             t += rng.uniform(0.5, 1.5) * settings_.exposure_step_every_s) {
            // A step either way, kept within twice the step of the start so the scene stays lit.
            const double step = rng.uniform(0.4, 1.0) * settings_.exposure_step;
            level *= level > 1.0 + settings_.exposure_step   ? 1.0 - step
                     : level < 1.0 - settings_.exposure_step ? 1.0 + step
                     : rng.uniform(0, 2) == 0                ? 1.0 - step
                                                             : 1.0 + step;
            exposure_steps_.emplace_back(t, level);
        }
    }
    // Occlusions in the middle of the walk (the map is made by then), apart from each other.
    if (settings_.hand_over_lens_s > 0 && duration > 4 * settings_.hand_over_lens_s + 4)
        occlusions_.push_back(
            {Occlusion::Kind::hand, rng.uniform(0.25, 0.45) * duration, settings_.hand_over_lens_s, true});
    if (settings_.passer_by_s > 0 && duration > 4 * settings_.passer_by_s + 4)
        occlusions_.push_back({Occlusion::Kind::passer_by, rng.uniform(0.55, 0.8) * duration,
                               settings_.passer_by_s, rng.uniform(0, 2) == 0});
}

float CameraEffects::gain(double t) const {
    // Two slow components, as auto-exposure hunting and passing light sources give.
    const double a = settings_.exposure_drift;
    double g = 1.0 + a * (0.7 * std::sin(2 * CV_PI * t / 9.0 + phase_) +
                          0.3 * std::sin(2 * CV_PI * t / 3.1 + 2 * phase_));
    // Auto-exposure steps, each settling exponentially from the level before.
    double level = 1.0;
    for (const auto& [at, to] : exposure_steps_) {
        if (at > t)
            break;
        level = to + (level - to) * std::exp(-(t - at) / settings_.exposure_settle_s);
    }
    return static_cast<float>(g * level);
}

void CameraEffects::apply_rolling_shutter(cv::Mat& bgr, const Eigen::Vector3d& w) {
    // Row y is read (y / height - 1/2) * readout after the middle row, whose instant the frame's
    // pose is: it sees the world as the camera turned by then would. The head's rotation is what
    // matters (120 deg/s over 30 ms moves the image by 30 px); its translation (under 4 cm) is
    // left out. The map is solved on a coarse grid and interpolated: it is smooth.
    const double readout = settings_.rolling_shutter_s;
    if (!(readout > 0) || !(w.norm() * readout * camera_.fx() > 0.2))
        return;
    constexpr int kStep = 16;
    const int gw = camera_.width() / kStep + 2, gh = camera_.height() / kStep + 2;
    cv::Mat gx(gh, gw, CV_32F), gy(gh, gw, CV_32F);
    for (int j = 0; j < gh; ++j) {
        const double y = j * kStep;
        const double tau = (y / camera_.height() - 0.5) * readout;
        const Eigen::Matrix3d r = Eigen::AngleAxisd(w.norm() * tau, w.normalized()).toRotationMatrix();
        for (int i = 0; i < gw; ++i) {
            const Eigen::Vector2d xn = camera_.undistort_pixel(Eigen::Vector2d(i * kStep, y));
            const Eigen::Vector3d ray = r * Eigen::Vector3d(xn.x(), xn.y(), 1.0);
            const Eigen::Vector2d src = ray.z() > 1e-6 ? camera_.project(ray) : Eigen::Vector2d(-1, -1);
            // The displacement, which varies slowly (the coordinates themselves would suffer from
            // the half-pixel offset of interpolating the grid).
            gx.at<float>(j, i) = static_cast<float>(src.x() - i * kStep);
            gy.at<float>(j, i) = static_cast<float>(src.y() - y);
        }
    }
    cv::Mat dx, dy;
    cv::resize(gx, dx, cv::Size(gw * kStep, gh * kStep), 0, 0, cv::INTER_LINEAR);
    cv::resize(gy, dy, cv::Size(gw * kStep, gh * kStep), 0, 0, cv::INTER_LINEAR);
    cv::Mat mx(camera_.height(), camera_.width(), CV_32F), my(camera_.height(), camera_.width(), CV_32F);
    for (int y = 0; y < camera_.height(); ++y) {
        const float* ddx = dx.ptr<float>(y + kStep / 2) + kStep / 2;
        const float* ddy = dy.ptr<float>(y + kStep / 2) + kStep / 2;
        float* px = mx.ptr<float>(y);
        float* py = my.ptr<float>(y);
        for (int x = 0; x < camera_.width(); ++x) {
            px[x] = static_cast<float>(x) + ddx[x];
            py[x] = static_cast<float>(y) + ddy[x];
        }
    }
    cv::remap(bgr, blurred_, mx, my, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    std::swap(bgr, blurred_);
}

void CameraEffects::apply_occlusion(cv::Mat& bgr, const Occlusion& o, double t) {
    const double u = (t - o.from_s) / o.seconds;  // 0..1 over the occlusion
    // Coming and going take a fifth of the time each.
    const double amount = std::clamp(std::min(u, 1.0 - u) / 0.2, 0.0, 1.0);
    if (o.kind == Occlusion::Kind::hand) {
        // Fingers over the lens: nearly black, some light leaking round one edge, no detail.
        cv::Mat dark;
        cv::GaussianBlur(bgr, dark, cv::Size(0, 0), 25);
        for (int y = 0; y < bgr.rows; ++y) {
            auto* p = bgr.ptr<cv::Vec3b>(y);
            const auto* d = dark.ptr<cv::Vec3b>(y);
            const double leak = 0.12 * y / bgr.rows;
            for (int x = 0; x < bgr.cols; ++x) {
                for (int c = 0; c < 3; ++c) {
                    const double covered = (0.03 + leak) * d[x][c] + 6;
                    p[x][c] = cv::saturate_cast<std::uint8_t>((1 - amount) * p[x][c] + amount * covered);
                }
            }
        }
        return;
    }
    // A passer-by close to the camera, crossing: half of the view at most, moving sideways.
    const int width = static_cast<int>(amount * 0.5 * bgr.cols);
    if (width <= 0)
        return;
    const int shift = static_cast<int>(u * bgr.cols);  // the coat moves as the person walks
    const int x0 = o.from_left ? 0 : bgr.cols - width;
    for (int y = 0; y < bgr.rows; ++y) {
        auto* p = bgr.ptr<cv::Vec3b>(y);
        const auto* c = coat_.ptr<cv::Vec3b>(y);
        for (int x = x0; x < x0 + width; ++x) {
            // A soft edge, as out of focus.
            const int from_edge = o.from_left ? x0 + width - x : x - x0;
            const double a = std::min(1.0, from_edge / 12.0);
            const cv::Vec3b& coat = c[(x + shift) % coat_.cols];
            for (int k = 0; k < 3; ++k)
                p[x][k] = cv::saturate_cast<std::uint8_t>((1 - a) * p[x][k] + a * coat[k]);
        }
    }
}

void CameraEffects::apply(cv::Mat& bgr, const Eigen::Vector3d& w, std::uint64_t frame_index, double t) {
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
    apply_rolling_shutter(bgr, w);
    for (const Occlusion& o : occlusions_) {
        if (o.covers(t))
            apply_occlusion(bgr, o, t);
    }
    if (!vignette_.empty()) {
        cv::Mat f;
        bgr.convertTo(f, CV_32FC3);
        cv::multiply(f, vignette_, f);
        f.convertTo(bgr, CV_8UC3);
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
