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
    // Corners of the simplified route within this stretch, turning the same way, are one turn (a
    // walked corner is rounded, and simplification leaves two or three vertices on it).
    double turn_merge_m = 2.0;
    double min_turn_deg = 45;  // a smaller change of direction is a bend, said only when it comes
};

// A turn of the route, for announcing it ahead.
struct TurnPoint {
    double s = 0;          // where along the dense route, metres
    double angle_deg = 0;  // change of direction, > 0 to the right
};

class Route {
  public:
    Route() = default;
    explicit Route(const std::vector<Eigen::Vector2d>& ground_points, const RouteOptions& options = {});

    const geometry::Polyline2d& dense() const { return dense_; }
    const geometry::Polyline2d& turns() const { return turns_; }
    const std::vector<TurnPoint>& turn_points() const { return turn_points_; }
    // Raw points (after smoothing), one per keyframe, for the paper's next-step rule.
    const std::vector<Eigen::Vector2d>& samples() const { return samples_; }
    const std::vector<double>& sample_s() const { return sample_s_; }  // arc length of each sample
    double length() const { return dense_.length(); }
    Eigen::Vector2d start() const { return samples_.front(); }
    Eigen::Vector2d end() const { return samples_.back(); }
    // Reversed (navigate the route backwards).
    Route reversed() const;

  private:
    void find_turn_points();

    std::vector<Eigen::Vector2d> samples_;
    std::vector<double> sample_s_;
    geometry::Polyline2d dense_, turns_;
    std::vector<TurnPoint> turn_points_;
    RouteOptions options_;
};

}  // namespace blindnav::guidance
