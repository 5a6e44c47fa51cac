#pragma once
// Where the pixels SLAM works in lie in the image as the camera read it, and back. SLAM's pixels
// are an ideal pinhole's, every row seen at the middle row's instant; the image as read went
// through the lens (its distortion) and, for a rolling shutter, was read row by row while the head
// turned at `angular_velocity` (camera/rolling_shutter.hpp). Whatever works on the image itself
// (aligning patches) goes through this.

#include <Eigen/Core>

#include "core/camera/pinhole_camera.hpp"
#include "core/camera/rolling_shutter.hpp"

namespace blindnav::camera {

class ImageModel {
  public:
    ImageModel() = default;  // the identity
    ImageModel(const PinholeCamera& lens, const RollingShutter& shutter);

    // True when the image as read is the ideal pinhole's (no distortion, a global shutter): both
    // directions then return their input unchanged.
    bool identity() const { return identity_; }
    Eigen::Vector2d to_ideal(const Eigen::Vector2d& image_px, const Eigen::Vector3d& angular_velocity) const;
    // The inverse of to_ideal (by iteration: the row read decides when, and when decides where).
    Eigen::Vector2d to_image(const Eigen::Vector2d& ideal_px, const Eigen::Vector3d& angular_velocity) const;

  private:
    PinholeCamera lens_, pinhole_;
    RollingShutter shutter_;
    bool identity_ = true;
};

}  // namespace blindnav::camera
