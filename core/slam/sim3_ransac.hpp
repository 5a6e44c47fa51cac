#pragma once
// A similarity between two sets of matched 3-D points by RANSAC over Umeyama fits of three pairs,
// refitted on every inlier: how loop closing relates two ends of one map, and how map merging
// relates two segments of a recording, each with its own coordinates and scale.

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "core/common/sim3.hpp"

namespace blindnav::slam {

struct Sim3RansacOptions {
    double inlier_distance = 0;  // in the target's units
    int min_inliers = 30;
    int iterations = 300;
    std::uint64_t seed = 0;  // repeatable
};

// x_to ~ S(x_from). Returns S with `inliers` (indices into the pairs), or nothing with fewer than
// min_inliers.
std::optional<Sim3> estimate_sim3_ransac(const std::vector<Eigen::Vector3d>& from,
                                         const std::vector<Eigen::Vector3d>& to,
                                         const Sim3RansacOptions& options, std::vector<std::size_t>* inliers);

// The least-squares similarity (Umeyama, with scale) taking `from` onto `to`.
Sim3 umeyama_sim3(const std::vector<Eigen::Vector3d>& from, const std::vector<Eigen::Vector3d>& to);

}  // namespace blindnav::slam
