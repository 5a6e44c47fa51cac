#include "core/geometry/polyline.hpp"

#include <algorithm>
#include <limits>

#include "core/geometry/ground_plane.hpp"

namespace blindnav::geometry {

Polyline2d::Polyline2d(std::vector<Eigen::Vector2d> points) {
    for (const auto& p : points) {
        if (points_.empty() || (p - points_.back()).norm() > 1e-9) {
            points_.push_back(p);
        }
    }
    cumulative_.resize(points_.size(), 0.0);
    for (std::size_t i = 1; i < points_.size(); ++i) {
        cumulative_[i] = cumulative_[i - 1] + (points_[i] - points_[i - 1]).norm();
    }
}

PolylineProjection Polyline2d::project(const Eigen::Vector2d& p) const {
    return project_within(p, -std::numeric_limits<double>::infinity(),
                          std::numeric_limits<double>::infinity());
}

PolylineProjection Polyline2d::project_within(const Eigen::Vector2d& p, double from, double to) const {
    PolylineProjection best;
    best.distance = std::numeric_limits<double>::infinity();
    if (points_.size() == 1) {
        best.distance = (p - points_[0]).norm();
        best.closest = points_[0];
        return best;
    }
    for (std::size_t i = 0; i + 1 < points_.size(); ++i) {
        if (cumulative_[i + 1] < from || cumulative_[i] > to) {
            continue;
        }
        const Eigen::Vector2d a = points_[i], b = points_[i + 1];
        const Eigen::Vector2d ab = b - a;
        const double len = cumulative_[i + 1] - cumulative_[i];
        double u = std::clamp((p - a).dot(ab) / (len * len), 0.0, 1.0);
        const double s = cumulative_[i] + u * len;
        if (s < from || s > to) {
            u = std::clamp(((s < from ? from : to) - cumulative_[i]) / len, 0.0, 1.0);
        }
        const Eigen::Vector2d c = a + u * ab;
        const double d = (p - c).norm();
        if (d < best.distance) {
            best.distance = d;
            best.arc_length = cumulative_[i] + u * len;
            best.segment = i;
            best.closest = c;
            best.signed_offset = (p - c).dot(right_of(ab / len)) >= 0 ? d : -d;
        }
    }
    return best;
}

Eigen::Vector2d Polyline2d::point_at(double s) const {
    if (points_.empty())
        return Eigen::Vector2d::Zero();
    if (s <= 0 || points_.size() == 1)
        return points_.front();
    if (s >= length())
        return points_.back();
    const auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), s);
    const std::size_t i = static_cast<std::size_t>(it - cumulative_.begin()) - 1;
    const double u = (s - cumulative_[i]) / (cumulative_[i + 1] - cumulative_[i]);
    return points_[i] + u * (points_[i + 1] - points_[i]);
}

Eigen::Vector2d Polyline2d::direction_at(double s) const {
    if (points_.size() < 2)
        return Eigen::Vector2d::UnitY();
    const auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), std::clamp(s, 0.0, length()));
    std::size_t i = static_cast<std::size_t>(it - cumulative_.begin());
    i = std::clamp<std::size_t>(i, 1, points_.size() - 1) - 1;
    return (points_[i + 1] - points_[i]).normalized();
}

namespace {

void rdp(const std::vector<Eigen::Vector2d>& pts, std::size_t first, std::size_t last, double tol,
         std::vector<bool>& keep) {
    if (last <= first + 1)
        return;
    const Eigen::Vector2d a = pts[first], b = pts[last];
    const Eigen::Vector2d ab = b - a;
    const double len = ab.norm();
    double worst = -1;
    std::size_t worst_i = first;
    for (std::size_t i = first + 1; i < last; ++i) {
        const Eigen::Vector2d ap = pts[i] - a;
        const double d = len < 1e-12 ? ap.norm() : std::abs(ab.x() * ap.y() - ab.y() * ap.x()) / len;
        if (d > worst) {
            worst = d;
            worst_i = i;
        }
    }
    if (worst > tol) {
        keep[worst_i] = true;
        rdp(pts, first, worst_i, tol, keep);
        rdp(pts, worst_i, last, tol, keep);
    }
}

}  // namespace

std::vector<Eigen::Vector2d> simplify_rdp(const std::vector<Eigen::Vector2d>& points, double tolerance) {
    if (points.size() <= 2)
        return points;
    std::vector<bool> keep(points.size(), false);
    keep.front() = keep.back() = true;
    rdp(points, 0, points.size() - 1, tolerance, keep);
    std::vector<Eigen::Vector2d> out;
    for (std::size_t i = 0; i < points.size(); ++i) {
        if (keep[i])
            out.push_back(points[i]);
    }
    return out;
}

}  // namespace blindnav::geometry
