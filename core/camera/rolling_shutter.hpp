#pragma once
// A rolling shutter reads the image row by row, top to bottom, over its readout time: a camera that
// turns meanwhile sees each row from a different direction (120 deg/s over a 30 ms readout skews
// the image by some 30 px). The frame's pose is the middle row's. Only the rotation during the
// readout is modelled: a walker's translation in that time is under 4 cm.
//
// Convention: the camera turns at `angular_velocity` (rad/s, about the camera's own axes, as a
// gyroscope measures it), so a ray d read at `row_time` seconds after the middle row points along
// exp(angular_velocity * row_time) d in the middle row's camera frame.

#include <numbers>

#include <Eigen/Geometry>

#include "core/camera/pinhole_camera.hpp"

namespace blindnav::camera {

class RollingShutter {
  public:
    RollingShutter() = default;  // a global shutter
    RollingShutter(double readout_s, int height) : readout_s_(readout_s), height_(height) {}

    bool active() const { return readout_s_ > 0 && height_ > 0; }
    double readout_s() const { return readout_s_; }
    // When the sensor row at `row` (a pixel row of the image as read, distorted) was read,
    // relative to the middle row: negative above it.
    double row_time(double row) const { return active() ? (row / height_ - 0.5) * readout_s_ : 0.0; }
    // How far the head turns, in degrees, while the rows are read at `rate_rad_s`: the skew of
    // the image between its first and last rows (0 for a global shutter).
    double skew_deg(double rate_rad_s) const { return rate_rad_s * readout_s_ * 180.0 / std::numbers::pi; }

  private:
    double readout_s_ = 0;
    int height_ = 0;
};

// The rotation that carries a ray read `row_time` after the middle row into the middle row's
// camera frame.
Eigen::Matrix3d readout_rotation(const Eigen::Vector3d& angular_velocity, double row_time);

// Where an ideal-pinhole pixel read `row_time` after the middle row would be in a global-shutter
// image taken at the middle row's instant (`pinhole`: the undistorted camera).
Eigen::Vector2d to_middle_row(const PinholeCamera& pinhole, const Eigen::Vector2d& pixel, double row_time,
                              const Eigen::Vector3d& angular_velocity);

// The angular velocity (camera frame, rad/s) of a camera whose world-to-camera pose went from
// `before` to `after` in `seconds`, turning at a constant rate.
Eigen::Vector3d angular_velocity_between(const Eigen::Isometry3d& before, const Eigen::Isometry3d& after,
                                         double seconds);

}  // namespace blindnav::camera
