#pragma once
// Linear (DLT) triangulation of one point from two views, with the checks every new map point
// must pass: in front of both cameras, enough parallax, small reprojection error in both.

#include <optional>

#include <Eigen/Geometry>

#include "core/camera/pinhole_camera.hpp"

namespace blindnav::solve {

Eigen::Vector3d triangulate_dlt(const Eigen::Matrix<double, 3, 4>& p1, const Eigen::Matrix<double, 3, 4>& p2,
                                const Eigen::Vector2d& x1, const Eigen::Vector2d& x2);

struct TriangulationCheck {
    double min_parallax_cos = 0.99998;  // cos of the smallest angle between the two rays (~0.36 deg)
    double sigma2_1 = 1, sigma2_2 = 1;  // pixel noise variance of each observation
};

// Triangulates undistorted pixels x1, x2 seen from world-to-camera poses t1, t2 of the ideal
// camera; nothing when a check fails.
std::optional<Eigen::Vector3d> triangulate_checked(const camera::PinholeCamera& camera,
                                                   const Eigen::Isometry3d& t1, const Eigen::Isometry3d& t2,
                                                   const Eigen::Vector2d& x1, const Eigen::Vector2d& x2,
                                                   const TriangulationCheck& check);

}  // namespace blindnav::solve
