#pragma once
// Pixel positions between a pyramid level and the full image. The pyramid is made by cv::resize,
// which maps pixel centres, (x + 0.5) * ratio - 0.5, with the ratio of the rounded sizes (640 / 179,
// not 1.2^7): ORB-SLAM's x * 1.2^level puts level-7 corners up to 1.3 px off, up and to the left.

#include <Eigen/Core>
#include <opencv2/core/types.hpp>

namespace blindnav::feature {

// Full-image pixels per level pixel, per axis.
inline Eigen::Vector2d level_ratio(cv::Size full, cv::Size level) {
    return {static_cast<double>(full.width) / level.width, static_cast<double>(full.height) / level.height};
}

inline Eigen::Vector2d level_to_full(const Eigen::Vector2d& p, cv::Size full, cv::Size level) {
    return (p.array() + 0.5) * level_ratio(full, level).array() - 0.5;
}

inline Eigen::Vector2d full_to_level(const Eigen::Vector2d& p, cv::Size full, cv::Size level) {
    return (p.array() + 0.5) / level_ratio(full, level).array() - 0.5;
}

}  // namespace blindnav::feature
