#pragma once
// The mean of a point set and its scatter about it (the covariance times the count): what a
// principal-axis or plane fit starts from.

#include <vector>

#include <Eigen/Core>

namespace blindnav::geometry {

struct PointSpread {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();  // sum of (p - mean)(p - mean)^T
};

// `points` must not be empty.
inline PointSpread point_spread(const std::vector<Eigen::Vector3d>& points) {
    PointSpread s;
    for (const auto& p : points)
        s.mean += p;
    s.mean /= static_cast<double>(points.size());
    for (const auto& p : points)
        s.scatter += (p - s.mean) * (p - s.mean).transpose();
    return s;
}

}  // namespace blindnav::geometry
