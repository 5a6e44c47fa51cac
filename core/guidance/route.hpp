#pragma once
// The route as guidance uses it: the recording's camera centres in recording order, in the ground
// plane (metres). Kept twice: dense and lightly smoothed (lateral distance is measured against this)
// and simplified to turn points by Ramer-Douglas-Peucker (instructions refer to these).

#include <vector>

#include <Eigen/Core>

#include "core/geometry/polyline.hpp"

namespace blindnav::guidance {

struct RouteOptions {
    int smoothing_half_window = 1;  // keyframes each side in the moving average
    double simplify_tolerance_m = 0.25;
};

class Route {
  public:
    Route() = default;
    explicit Route(const std::vector<Eigen::Vector2d>& ground_points, const RouteOptions& options = {});

    const geometry::Polyline2d& dense() const { return dense_; }
    const geometry::Polyline2d& turns() const { return turns_; }
    // Raw points (after smoothing), one per keyframe, for the paper's next-step rule.
    const std::vector<Eigen::Vector2d>& samples() const { return samples_; }
    const std::vector<double>& sample_s() const { return sample_s_; }  // arc length of each sample
    double length() const { return dense_.length(); }
    Eigen::Vector2d start() const { return samples_.front(); }
    Eigen::Vector2d end() const { return samples_.back(); }
    // Reversed (navigate the route backwards).
    Route reversed() const;

  private:
    std::vector<Eigen::Vector2d> samples_;
    std::vector<double> sample_s_;
    geometry::Polyline2d dense_, turns_;
    RouteOptions options_;
};

}  // namespace blindnav::guidance
