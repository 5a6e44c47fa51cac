#include "core/match/patch_alignment.hpp"

#include <array>
#include <cmath>
#include <cstdint>

#include <Eigen/LU>

namespace blindnav::match {
namespace {

constexpr int kN = kAlignmentPatch;
constexpr int kCount = kN * kN;
constexpr double kHalf = kN / 2.0;

double bilinear(const cv::Mat& img, double x, double y) {
    const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
    const double ax = x - x0, ay = y - y0;
    const std::uint8_t* r0 = img.ptr<std::uint8_t>(y0) + x0;
    const std::uint8_t* r1 = img.ptr<std::uint8_t>(y0 + 1) + x0;
    return (1 - ay) * ((1 - ax) * r0[0] + ax * r0[1]) + ay * ((1 - ax) * r1[0] + ax * r1[1]);
}

// Whether every bilinear sample within `reach` of (x, y) stays inside the image.
bool inside(const cv::Mat& img, double x, double y, double reach) {
    return x - reach >= 0 && y - reach >= 0 && x + reach < img.cols - 1 && y + reach < img.rows - 1;
}

// Zero mean, unit variance in place; returns the standard deviation before.
double normalize(std::array<double, kCount>& v) {
    double mean = 0;
    for (double x : v)
        mean += x;
    mean /= kCount;
    double var = 0;
    for (double& x : v) {
        x -= mean;
        var += x * x;
    }
    const double sd = std::sqrt(var / kCount);
    if (sd > 0)
        for (double& x : v)
            x /= sd;
    return sd;
}

}  // namespace

PatchAlignment align_patch(const cv::Mat& reference, const Eigen::Vector2d& reference_px,
                           const Eigen::Matrix2d& affine, const cv::Mat& current, Eigen::Vector2d& current_px,
                           const PatchAlignmentOptions& options) {
    if (reference.type() != CV_8UC1 || current.type() != CV_8UC1)
        return PatchAlignment::not_applicable;
    const double det = affine.determinant();
    if (!(std::abs(det) > 0.25 && std::abs(det) < 4))
        return PatchAlignment::not_applicable;  // views too unlike for a translation-only fit
    const Eigen::Matrix2d to_reference = affine.inverse();
    const double reach = to_reference.cwiseAbs().rowwise().sum().maxCoeff() * (kHalf + 1) + 1;
    if (!inside(reference, reference_px.x(), reference_px.y(), reach) ||
        !inside(current, current_px.x(), current_px.y(), kHalf + options.max_shift_px + 1))
        return PatchAlignment::not_applicable;

    // The reference patch on the current level's grid, with a one-pixel border for its gradient.
    constexpr int kB = kN + 2;
    std::array<double, kB * kB> warped{};
    for (int j = 0; j < kB; ++j) {
        for (int i = 0; i < kB; ++i) {
            const Eigen::Vector2d offset = to_reference * Eigen::Vector2d(i - kHalf - 0.5, j - kHalf - 0.5);
            warped[static_cast<std::size_t>(j * kB + i)] =
                bilinear(reference, reference_px.x() + offset.x(), reference_px.y() + offset.y());
        }
    }
    std::array<double, kCount> tmpl{}, gx{}, gy{};
    for (int j = 0; j < kN; ++j) {
        for (int i = 0; i < kN; ++i) {
            auto w = [&](int di, int dj) {
                return warped[static_cast<std::size_t>((j + 1 + dj) * kB + i + 1 + di)];
            };
            const auto k = static_cast<std::size_t>(j * kN + i);
            tmpl[k] = w(0, 0);
            gx[k] = 0.5 * (w(1, 0) - w(-1, 0));
            gy[k] = 0.5 * (w(0, 1) - w(0, -1));
        }
    }
    const double contrast = normalize(tmpl);
    if (contrast < options.min_contrast)
        return PatchAlignment::not_applicable;
    Eigen::Matrix2d hessian = Eigen::Matrix2d::Zero();
    for (std::size_t k = 0; k < kCount; ++k) {
        gx[k] /= contrast;
        gy[k] /= contrast;
        hessian(0, 0) += gx[k] * gx[k];
        hessian(0, 1) += gx[k] * gy[k];
        hessian(1, 1) += gy[k] * gy[k];
    }
    hessian(1, 0) = hessian(0, 1);
    if (hessian.determinant() < 1e-6)
        return PatchAlignment::not_applicable;  // an edge or a flat patch: no 2-D position
    const Eigen::Matrix2d inverse_hessian = hessian.inverse();

    Eigen::Vector2d p = current_px;
    std::array<double, kCount> patch{};
    for (int iteration = 0; iteration < options.max_iterations; ++iteration) {
        for (int j = 0; j < kN; ++j)
            for (int i = 0; i < kN; ++i)
                patch[static_cast<std::size_t>(j * kN + i)] =
                    bilinear(current, p.x() + i - kHalf + 0.5, p.y() + j - kHalf + 0.5);
        if (normalize(patch) < 1.0)
            return PatchAlignment::mismatch;  // the current patch is flat: nothing of the reference
        Eigen::Vector2d b = Eigen::Vector2d::Zero();
        double correlation = 0;
        for (std::size_t k = 0; k < kCount; ++k) {
            const double r = patch[k] - tmpl[k];
            b.x() += gx[k] * r;
            b.y() += gy[k] * r;
            correlation += patch[k] * tmpl[k];
        }
        correlation /= kCount;
        // Inverse compositional: the template's step, undone on the current position.
        const Eigen::Vector2d step = inverse_hessian * b;
        p -= step;
        if ((p - current_px).cwiseAbs().maxCoeff() > options.max_shift_px)
            return PatchAlignment::mismatch;
        if (step.norm() < options.converged_px) {
            if (correlation < options.min_correlation)
                return PatchAlignment::mismatch;
            current_px = p;
            return PatchAlignment::aligned;
        }
    }
    return PatchAlignment::mismatch;  // did not settle
}

}  // namespace blindnav::match
