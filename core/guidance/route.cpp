#include "core/guidance/route.hpp"

#include <algorithm>
#include <cmath>

#include "core/geometry/ground_plane.hpp"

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
    find_turn_points();
}

void Route::find_turn_points() {
    // Each interior corner of the simplified route, merged with its neighbours when they are close
    // and turn the same way; the turn sits at the angle-weighted middle of its corners.
    const auto& p = turns_.points();
    struct Group {
        double angle = 0, weighted_s = 0, weight = 0, first_s = 0;
    };
    std::vector<Group> groups;
    for (std::size_t i = 1; i + 1 < p.size(); ++i) {
        const double a = geometry::signed_angle_right(p[i] - p[i - 1], p[i + 1] - p[i]) * 180.0 / M_PI;
        const double s = dense_.project(p[i]).arc_length;
        if (!groups.empty() && s - groups.back().first_s < options_.turn_merge_m &&
            (groups.back().angle > 0) == (a > 0)) {
            Group& g = groups.back();
            g.angle += a;
            g.weighted_s += s * std::abs(a);
            g.weight += std::abs(a);
        } else {
            groups.push_back({a, s * std::abs(a), std::abs(a), s});
        }
    }
    for (const Group& g : groups) {
        if (std::abs(g.angle) >= options_.min_turn_deg && g.weight > 0)
            turn_points_.push_back({g.weighted_s / g.weight, g.angle});
    }
}

Route Route::reversed() const {
    std::vector<Eigen::Vector2d> r(samples_.rbegin(), samples_.rend());
    RouteOptions o = options_;
    o.smoothing_half_window = 0;  // already smoothed
    return Route(r, o);
}

}  // namespace blindnav::guidance
