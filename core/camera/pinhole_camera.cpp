#include "core/camera/pinhole_camera.hpp"

#include <Eigen/LU>

namespace blindnav::camera {

PinholeCamera::PinholeCamera(double fx, double fy, double cx, double cy, int width, int height, Distortion d)
    : fx_(fx), fy_(fy), cx_(cx), cy_(cy), width_(width), height_(height), distortion_(d) {}

Eigen::Matrix3d PinholeCamera::K() const {
    Eigen::Matrix3d k;
    k << fx_, 0, cx_, 0, fy_, cy_, 0, 0, 1;
    return k;
}

Eigen::Vector2d PinholeCamera::distort_normalized(const Eigen::Vector2d& xn) const {
    const Distortion& d = distortion_;
    const double x = xn.x(), y = xn.y();
    const double r2 = x * x + y * y;
    const double radial = 1 + r2 * (d.k1 + r2 * (d.k2 + r2 * d.k3));
    const double xd = x * radial + 2 * d.p1 * x * y + d.p2 * (r2 + 2 * x * x);
    const double yd = y * radial + d.p1 * (r2 + 2 * y * y) + 2 * d.p2 * x * y;
    return {xd, yd};
}

Eigen::Vector2d PinholeCamera::project(const Eigen::Vector3d& p_cam) const {
    const Eigen::Vector2d xd = distort_normalized({p_cam.x() / p_cam.z(), p_cam.y() / p_cam.z()});
    return {fx_ * xd.x() + cx_, fy_ * xd.y() + cy_};
}

Eigen::Vector2d PinholeCamera::undistort_pixel(const Eigen::Vector2d& pixel) const {
    const Eigen::Vector2d xd((pixel.x() - cx_) / fx_, (pixel.y() - cy_) / fy_);
    if (distortion_.is_zero()) {
        return xd;
    }
    // Newton's method on distort(x) = xd with the analytic Jacobian; starts from the distorted point
    // and converges in a few steps for real lenses.
    const Distortion& d = distortion_;
    Eigen::Vector2d x = xd;
    for (int i = 0; i < 20; ++i) {
        const Eigen::Vector2d err = distort_normalized(x) - xd;
        if (err.squaredNorm() < 1e-26) {
            break;
        }
        const double u = x.x(), v = x.y(), r2 = u * u + v * v;
        const double radial = 1 + r2 * (d.k1 + r2 * (d.k2 + r2 * d.k3));
        const double dr = d.k1 + r2 * (2 * d.k2 + 3 * d.k3 * r2);  // d radial / d r2
        Eigen::Matrix2d jacobian;
        jacobian << radial + 2 * u * u * dr + 2 * d.p1 * v + 6 * d.p2 * u,
            2 * u * v * dr + 2 * d.p1 * u + 2 * d.p2 * v, 2 * u * v * dr + 2 * d.p1 * u + 2 * d.p2 * v,
            radial + 2 * v * v * dr + 6 * d.p1 * v + 2 * d.p2 * u;
        x -= jacobian.inverse() * err;
    }
    return x;
}

Eigen::Vector2d PinholeCamera::undistorted_pixel(const Eigen::Vector2d& pixel) const {
    const Eigen::Vector2d xn = undistort_pixel(pixel);
    return {fx_ * xn.x() + cx_, fy_ * xn.y() + cy_};
}

}  // namespace blindnav::camera
