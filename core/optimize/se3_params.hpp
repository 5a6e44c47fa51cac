#pragma once
// World-to-camera pose <-> 6 parameters (angle-axis, translation).

#include <array>

#include <Eigen/Geometry>

namespace blindnav::optimize {

std::array<double, 6> to_params(const Eigen::Isometry3d& world_to_camera);
Eigen::Isometry3d from_params(const double* params);

}  // namespace blindnav::optimize
