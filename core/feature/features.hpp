#pragma once
// The features of one image: ORB keypoints (pixel position in the distorted image, pyramid level,
// orientation), their undistorted positions, and 256-bit descriptors.

#include <array>
#include <bit>
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core/types.hpp>

namespace blindnav::feature {

using Descriptor = std::array<std::uint64_t, 4>;

inline int hamming(const Descriptor& a, const Descriptor& b) {
    return std::popcount(a[0] ^ b[0]) + std::popcount(a[1] ^ b[1]) + std::popcount(a[2] ^ b[2]) +
           std::popcount(a[3] ^ b[3]);
}

struct Features {
    std::vector<cv::KeyPoint> keypoints;       // octave = pyramid level, angle in degrees
    std::vector<Eigen::Vector2d> undistorted;  // ideal pinhole pixel coordinates
    std::vector<Descriptor> descriptors;

    std::size_t size() const { return keypoints.size(); }
};

}  // namespace blindnav::feature
