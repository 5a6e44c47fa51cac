#include "core/feature/feature_grid.hpp"

#include <algorithm>
#include <cmath>

namespace blindnav::feature {

FeatureGrid::FeatureGrid(const Features& features, int width, int height)
    : cell_w_(static_cast<double>(width) / kCols), cell_h_(static_cast<double>(height) / kRows) {
    positions_ = features.undistorted;
    levels_.reserve(features.size());
    for (const auto& k : features.keypoints)
        levels_.push_back(k.octave);
    std::vector<int> cell_of(features.size(), -1);
    offsets_.assign(kCols * kRows + 1, 0);
    for (std::size_t i = 0; i < features.size(); ++i) {
        const Eigen::Vector2d& p = features.undistorted[i];
        const double fx = std::floor(p.x() / cell_w_), fy = std::floor(p.y() / cell_h_);
        if (!(fx >= 0 && fy >= 0 && fx < kCols && fy < kRows))
            continue;  // undistorted outside the frame
        cell_of[i] = static_cast<int>(fy) * kCols + static_cast<int>(fx);
        ++offsets_[static_cast<std::size_t>(cell_of[i]) + 1];
    }
    for (std::size_t c = 1; c < offsets_.size(); ++c)
        offsets_[c] += offsets_[c - 1];
    indices_.resize(static_cast<std::size_t>(offsets_.back()));
    std::vector<int> fill(offsets_.begin(), offsets_.end() - 1);
    for (std::size_t i = 0; i < features.size(); ++i) {
        if (cell_of[i] >= 0)
            indices_[static_cast<std::size_t>(fill[static_cast<std::size_t>(cell_of[i])]++)] =
                static_cast<int>(i);
    }
}

std::vector<int> FeatureGrid::in_area(double x, double y, double r, int min_level, int max_level) const {
    std::vector<int> out;
    if (offsets_.empty() || !std::isfinite(x) || !std::isfinite(y) || !std::isfinite(r))
        return out;
    // Clamped as doubles first: a far-off projection must not overflow the int conversion.
    auto cell = [](double v, double size, int count) {
        return static_cast<int>(std::clamp(std::floor(v / size), -1.0, static_cast<double>(count)));
    };
    const int x0 = std::max(0, cell(x - r, cell_w_, kCols));
    const int x1 = std::min(kCols - 1, cell(x + r, cell_w_, kCols));
    const int y0 = std::max(0, cell(y - r, cell_h_, kRows));
    const int y1 = std::min(kRows - 1, cell(y + r, cell_h_, kRows));
    const double r2 = r * r;
    for (int cy = y0; cy <= y1; ++cy) {
        for (int cx = x0; cx <= x1; ++cx) {
            const auto c = static_cast<std::size_t>(cy * kCols + cx);
            for (int k = offsets_[c]; k < offsets_[c + 1]; ++k) {
                const int i = indices_[static_cast<std::size_t>(k)];
                const auto ui = static_cast<std::size_t>(i);
                const int level = levels_[ui];
                if (level < min_level || (max_level >= 0 && level > max_level))
                    continue;
                if ((positions_[ui] - Eigen::Vector2d(x, y)).squaredNorm() <= r2)
                    out.push_back(i);
            }
        }
    }
    return out;
}

}  // namespace blindnav::feature
