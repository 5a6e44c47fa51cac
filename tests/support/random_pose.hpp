#pragma once
// A random rigid pose for property tests: a uniformly random rotation, a translation of unit scale.

#include <random>

#include <Eigen/Geometry>

namespace blindnav::test {

inline Eigen::Isometry3d random_pose(std::mt19937_64& rng) {
    std::normal_distribution<double> n(0, 1);
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
    t.translation() = Eigen::Vector3d(n(rng), n(rng), n(rng));
    return t;
}

}  // namespace blindnav::test
