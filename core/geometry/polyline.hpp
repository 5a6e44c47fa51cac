#pragma once
// A path in the ground plane: distance of a point from it, arc length, points along it.
// Lateral distance is measured to the segments, not to the vertices (a route sampled every
// keyframe would otherwise be off by half the sampling distance).

#include <vector>

#include <Eigen/Core>

namespace blindnav::geometry {

struct PolylineProjection {
    double distance = 0;       // from the point to the polyline
    double arc_length = 0;     // of the closest point, from the start
    double signed_offset = 0;  // > 0 when the point is to the right of the direction of travel
    std::size_t segment = 0;   // index of the segment holding the closest point
    Eigen::Vector2d closest = Eigen::Vector2d::Zero();
};

class Polyline2d {
  public:
    Polyline2d() = default;
    explicit Polyline2d(std::vector<Eigen::Vector2d> points);  // consecutive duplicates are dropped

    const std::vector<Eigen::Vector2d>& points() const { return points_; }
    double length() const { return cumulative_.empty() ? 0 : cumulative_.back(); }
    bool empty() const { return points_.size() < 2; }

    PolylineProjection project(const Eigen::Vector2d& p) const;
    // Like project(), but only among segments whose arc length lies in [from, to]: keeps a
    // walker on its stretch where the path passes close to itself (a loop).
    PolylineProjection project_within(const Eigen::Vector2d& p, double from, double to) const;
    Eigen::Vector2d point_at(double arc_length) const;      // clamped to [0, length]
    Eigen::Vector2d direction_at(double arc_length) const;  // unit tangent of the segment there

  private:
    std::vector<Eigen::Vector2d> points_;
    std::vector<double> cumulative_;  // arc length at each point
};

// Ramer-Douglas-Peucker simplification; the first and last points are always kept.
std::vector<Eigen::Vector2d> simplify_rdp(const std::vector<Eigen::Vector2d>& points, double tolerance);

}  // namespace blindnav::geometry
