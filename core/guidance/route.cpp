#include "core/guidance/route.hpp"

#include <algorithm>

namespace blindnav::guidance {

Route::Route(const std::vector<Eigen::Vector2d>& points, const RouteOptions& options) : options_(options) {
    // Moving average: the helper's head sway and stride do not belong to the route.
    const int n = static_cast<int>(points.size());
    for (int i = 0; i < n; ++i) {
        const int w = std::min({options.smoothing_half_window, i, n - 1 - i});  // ends stay where they are
        Eigen::Vector2d sum = Eigen::Vector2d::Zero();
        for (int j = i - w; j <= i + w; ++j)
            sum += points[static_cast<std::size_t>(j)];
        samples_.push_back(sum / (2 * w + 1));
    }
    dense_ = geometry::Polyline2d(samples_);
    double s = 0;
    for (std::size_t i = 0; i < samples_.size(); ++i) {
        if (i > 0)
            s += (samples_[i] - samples_[i - 1]).norm();
        sample_s_.push_back(s);
    }
    turns_ = geometry::Polyline2d(geometry::simplify_rdp(samples_, options.simplify_tolerance_m));
}

Route Route::reversed() const {
    std::vector<Eigen::Vector2d> r(samples_.rbegin(), samples_.rend());
    RouteOptions o = options_;
    o.smoothing_half_window = 0;  // already smoothed
    return Route(r, o);
}

}  // namespace blindnav::guidance
