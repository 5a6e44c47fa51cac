#include "core/camera/rolling_shutter.hpp"

namespace blindnav::camera {

Eigen::Matrix3d readout_rotation(const Eigen::Vector3d& angular_velocity, double row_time) {
    const Eigen::Vector3d phi = angular_velocity * row_time;
    const double angle = phi.norm();
    if (angle < 1e-12)
        return Eigen::Matrix3d::Identity();
    return Eigen::AngleAxisd(angle, phi / angle).toRotationMatrix();
}

Eigen::Vector2d to_middle_row(const PinholeCamera& pinhole, const Eigen::Vector2d& pixel, double row_time,
                              const Eigen::Vector3d& angular_velocity) {
    if (row_time == 0 || angular_velocity.isZero())
        return pixel;
    const Eigen::Vector3d ray((pixel.x() - pinhole.cx()) / pinhole.fx(),
                              (pixel.y() - pinhole.cy()) / pinhole.fy(), 1.0);
    const Eigen::Vector3d m = readout_rotation(angular_velocity, row_time) * ray;
    if (m.z() <= 1e-9)
        return pixel;  // not for rays at right angles to the view (a rotation of 90 degrees)
    return {pinhole.fx() * m.x() / m.z() + pinhole.cx(), pinhole.fy() * m.y() / m.z() + pinhole.cy()};
}

Eigen::Vector3d angular_velocity_between(const Eigen::Isometry3d& before, const Eigen::Isometry3d& after,
                                         double seconds) {
    if (!(seconds > 0))
        return Eigen::Vector3d::Zero();
    // World-to-camera rotations: R(t + s) = exp(-w s) R(t) for a camera turning at w about its
    // own axes (its camera-to-world rotation gains exp(w s) on the right).
    const Eigen::AngleAxisd step(after.linear() * before.linear().transpose());
    return -step.axis() * step.angle() / seconds;
}

}  // namespace blindnav::camera
