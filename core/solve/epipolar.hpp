#pragma once
// Epipolar geometry between two posed views of the same ideal pinhole camera.

#include <Eigen/Geometry>

namespace blindnav::solve {

// Fundamental matrix taking undistorted pixels x1 of view 1 to epipolar lines l2 = F x1 in view 2,
// from the world-to-camera poses of both views and the camera matrix K.
inline Eigen::Matrix3d fundamental_matrix(const Eigen::Isometry3d& world_to_camera1,
                                          const Eigen::Isometry3d& world_to_camera2,
                                          const Eigen::Matrix3d& k) {
    const Eigen::Isometry3d t21 = world_to_camera2 * world_to_camera1.inverse();
    const Eigen::Vector3d t = t21.translation();
    Eigen::Matrix3d t_cross;
    t_cross << 0, -t.z(), t.y(), t.z(), 0, -t.x(), -t.y(), t.x(), 0;
    const Eigen::Matrix3d kinv = k.inverse();
    return kinv.transpose() * t_cross * t21.linear() * kinv;
}

}  // namespace blindnav::solve
