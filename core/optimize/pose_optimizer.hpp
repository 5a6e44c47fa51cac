#pragma once
// Pose-only optimization of one frame against fixed map points, with a robust (Huber) loss and
// ORB-SLAM's schedule: four rounds, observations re-classified as inliers or outliers between rounds.

#include <vector>

#include <Eigen/Geometry>

#include "core/camera/pinhole_camera.hpp"

namespace blindnav::optimize {

struct PoseObservation {
    Eigen::Vector2d pixel = Eigen::Vector2d::Zero();  // undistorted
    Eigen::Vector3d point = Eigen::Vector3d::Zero();  // world
    double information = 1.0;                         // 1 / sigma^2 of the level
    bool outlier = false;
};

// `camera` is the ideal pinhole (observations are undistorted). Refines `world_to_camera` in place
// and flags outliers. Returns the number of inliers.
int optimize_pose(const camera::PinholeCamera& camera, std::vector<PoseObservation>& observations,
                  Eigen::Isometry3d& world_to_camera);

}  // namespace blindnav::optimize
