#include "core/camera/image_model.hpp"

namespace blindnav::camera {

ImageModel::ImageModel(const PinholeCamera& lens, const RollingShutter& shutter)
    : lens_(lens),
      pinhole_(lens.fx(), lens.fy(), lens.cx(), lens.cy(), lens.width(), lens.height()),
      shutter_(shutter),
      identity_(lens.distortion().is_zero() && !shutter.active()) {}

Eigen::Vector2d ImageModel::to_ideal(const Eigen::Vector2d& image_px, const Eigen::Vector3d& w) const {
    if (identity_)
        return image_px;
    return to_middle_row(pinhole_, lens_.undistorted_pixel(image_px), shutter_.row_time(image_px.y()), w);
}

Eigen::Vector2d ImageModel::to_image(const Eigen::Vector2d& ideal_px, const Eigen::Vector3d& w) const {
    if (identity_)
        return ideal_px;
    auto through_lens = [&](const Eigen::Vector2d& ideal) {
        return lens_.project(Eigen::Vector3d((ideal.x() - pinhole_.cx()) / pinhole_.fx(),
                                             (ideal.y() - pinhole_.cy()) / pinhole_.fy(), 1.0));
    };
    Eigen::Vector2d image = through_lens(ideal_px);
    if (!shutter_.active())
        return image;
    // A row moves by well under a pixel per pixel of row (30 px over 480 rows at 2 rad/s): a few
    // rounds settle it to far below a pixel.
    for (int round = 0; round < 4; ++round)
        image = through_lens(to_middle_row(pinhole_, ideal_px, shutter_.row_time(image.y()), -w));
    return image;
}

}  // namespace blindnav::camera
