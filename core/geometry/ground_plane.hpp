#pragma once
// The ground-plane convention shared by the simulator and guidance.
//
// World frame: right-handed, y up, the floor at y = 0. A ground point is (x, z) of the world.
// Seen from above, a walker facing direction f has its right hand at right_of(f) = (-f.z, f.x):
// facing +z, the right hand points to -x. Signed angles are positive to the right.

#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace blindnav::geometry {

inline Eigen::Vector2d to_ground(const Eigen::Vector3d& p) {
    return {p.x(), p.z()};
}
inline Eigen::Vector3d from_ground(const Eigen::Vector2d& g, double height) {
    return {g.x(), height, g.y()};
}

inline Eigen::Vector2d right_of(const Eigen::Vector2d& forward) {
    return {-forward.y(), forward.x()};
}

// Signed angle (radians) from `forward` to `direction`, positive when `direction` lies to the right.
inline double signed_angle_right(const Eigen::Vector2d& forward, const Eigen::Vector2d& direction) {
    return std::atan2(direction.dot(right_of(forward)), direction.dot(forward));
}

// Camera (x right, y down, z forward) looking along a world direction, with world y up.
// Throws nothing; `forward` must not be vertical.
inline Eigen::Matrix3d look_rotation(const Eigen::Vector3d& forward) {
    const Eigen::Vector3d z = forward.normalized();
    const Eigen::Vector3d x = (-Eigen::Vector3d::UnitY()).cross(z).normalized();
    const Eigen::Vector3d y = z.cross(x);
    Eigen::Matrix3d r;
    r.col(0) = x;
    r.col(1) = y;
    r.col(2) = z;
    return r;  // camera-to-world
}

// The direction a camera faces, in the ground plane (unit; camera z axis projected).
inline Eigen::Vector2d ground_heading(const Eigen::Isometry3d& camera_to_world) {
    const Eigen::Vector3d z = camera_to_world.linear().col(2);
    return Eigen::Vector2d(z.x(), z.z()).normalized();
}

}  // namespace blindnav::geometry
