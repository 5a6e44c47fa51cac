#pragma once
// Pinhole camera with Brown-Conrady distortion (k1, k2, p1, p2, k3), the model of OpenCV's
// calibration and of ORB-SLAM's "PinHole" settings. Camera frame: x right, y down, z forward.

#include <Eigen/Core>

namespace blindnav::camera {

struct Distortion {
    double k1 = 0, k2 = 0, p1 = 0, p2 = 0, k3 = 0;
    bool is_zero() const { return k1 == 0 && k2 == 0 && p1 == 0 && p2 == 0 && k3 == 0; }
};

class PinholeCamera {
  public:
    PinholeCamera() = default;
    PinholeCamera(double fx, double fy, double cx, double cy, int width, int height, Distortion d = {});

    double fx() const { return fx_; }
    double fy() const { return fy_; }
    double cx() const { return cx_; }
    double cy() const { return cy_; }
    int width() const { return width_; }
    int height() const { return height_; }
    const Distortion& distortion() const { return distortion_; }
    Eigen::Matrix3d K() const;

    // Point in the camera frame (z > 0) to distorted pixel coordinates.
    Eigen::Vector2d project(const Eigen::Vector3d& p_cam) const;
    // Normalized undistorted coordinates (x/z, y/z) to distorted pixels, and back. The inverse is
    // iterative (Newton), exact to 1e-6 pixel for the distortion of real lenses.
    Eigen::Vector2d distort_normalized(const Eigen::Vector2d& xn) const;
    Eigen::Vector2d undistort_pixel(const Eigen::Vector2d& pixel) const;  // -> normalized
    // Undistorted pixel (the ideal pinhole image), as SLAM uses for keypoints.
    Eigen::Vector2d undistorted_pixel(const Eigen::Vector2d& pixel) const;

    bool in_image(const Eigen::Vector2d& pixel, double border = 0) const {
        return pixel.x() >= border && pixel.y() >= border && pixel.x() < width_ - border &&
               pixel.y() < height_ - border;
    }

  private:
    double fx_ = 1, fy_ = 1, cx_ = 0, cy_ = 0;
    int width_ = 0, height_ = 0;
    Distortion distortion_;
};

}  // namespace blindnav::camera
