#include "core/feature/feature_grid.hpp"

#include <algorithm>
#include <cmath>

namespace blindnav::feature {

FeatureGrid::FeatureGrid(const Features& features, int width, int height)
    : cell_w_(static_cast<double>(width) / kCols), cell_h_(static_cast<double>(height) / kRows),
      cells_(kCols * kRows) {
    positions_ = features.undistorted;
    levels_.reserve(features.size());
    for (const auto& k : features.keypoints) levels_.push_back(k.octave);
    for (std::size_t i = 0; i < features.size(); ++i) {
        const Eigen::Vector2d& p = features.undistorted[i];
        const int cx = static_cast<int>(std::floor(p.x() / cell_w_)), cy = static_cast<int>(std::floor(p.y() / cell_h_));
        if (cx < 0 || cy < 0 || cx >= kCols || cy >= kRows) continue;  // undistorted outside the frame
        cells_[static_cast<std::size_t>(cy * kCols + cx)].push_back(static_cast<int>(i));
    }
}

std::vector<int> FeatureGrid::in_area(double x, double y, double r, int min_level, int max_level) const {
    std::vector<int> out;
    if (cells_.empty()) return out;
    const int x0 = std::max(0, static_cast<int>(std::floor((x - r) / cell_w_)));
    const int x1 = std::min(kCols - 1, static_cast<int>(std::floor((x + r) / cell_w_)));
    const int y0 = std::max(0, static_cast<int>(std::floor((y - r) / cell_h_)));
    const int y1 = std::min(kRows - 1, static_cast<int>(std::floor((y + r) / cell_h_)));
    const double r2 = r * r;
    for (int cy = y0; cy <= y1; ++cy) {
        for (int cx = x0; cx <= x1; ++cx) {
            for (int i : cells_[static_cast<std::size_t>(cy * kCols + cx)]) {
                const auto ui = static_cast<std::size_t>(i);
                const int level = levels_[ui];
                if (level < min_level || (max_level >= 0 && level > max_level)) continue;
                if ((positions_[ui] - Eigen::Vector2d(x, y)).squaredNorm() <= r2) out.push_back(i);
            }
        }
    }
    return out;
}

}  // namespace blindnav::feature
