// A rolling shutter's model against geometry computed here and against the simulator's rendering
// of one: the row times, the rate between two poses in the convention of a gyroscope (the
// walker's), and the correction of a skewed edge back to where a global shutter saw it.
#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "core/camera/image_model.hpp"
#include "core/camera/rolling_shutter.hpp"
#include "core/sim/camera_effects.hpp"

namespace blindnav {
namespace {

const camera::PinholeCamera kCamera(500, 500, 320, 240, 640, 480);
constexpr double kReadout = 0.03;

Eigen::Matrix3d turn(const Eigen::Vector3d& rotation_vector) {
    const double a = rotation_vector.norm();
    return a == 0 ? Eigen::Matrix3d::Identity()
                  : Eigen::AngleAxisd(a, rotation_vector / a).toRotationMatrix();
}

TEST(RollingShutter, RowsAreReadOverTheReadoutAroundTheMiddleRow) {
    const camera::RollingShutter shutter(kReadout, 480);
    EXPECT_TRUE(shutter.active());
    EXPECT_DOUBLE_EQ(shutter.row_time(240), 0.0);
    EXPECT_DOUBLE_EQ(shutter.row_time(0), -kReadout / 2);
    EXPECT_DOUBLE_EQ(shutter.row_time(480), kReadout / 2);
    EXPECT_DOUBLE_EQ(shutter.row_time(120), -kReadout / 4);
    const camera::RollingShutter global;
    EXPECT_FALSE(global.active());
    EXPECT_EQ(global.row_time(0), 0.0);
}

// A gyroscope's rate w turns the camera-to-world rotation by exp(w dt) on the right (the walker
// computes its rate so); the rate between the world-to-camera poses comes back as w.
TEST(RollingShutter, TheRateBetweenTwoPosesIsTheGyroscopesRate) {
    const Eigen::Vector3d w(0.4, -1.9, 0.25);
    const double dt = 1.0 / 30;
    Eigen::Isometry3d c2w0 = Eigen::Isometry3d::Identity();
    c2w0.linear() = turn(Eigen::Vector3d(0.3, 1.2, -0.1));
    c2w0.translation() = Eigen::Vector3d(1, 2, 3);
    Eigen::Isometry3d c2w1 = c2w0;
    c2w1.linear() = c2w0.linear() * turn(w * dt);
    c2w1.translation() += Eigen::Vector3d(0.04, 0, 0.01);
    const Eigen::Vector3d got = camera::angular_velocity_between(c2w0.inverse(), c2w1.inverse(), dt);
    EXPECT_LT((got - w).norm(), 1e-9) << got.transpose();
    EXPECT_TRUE(camera::angular_velocity_between(c2w0.inverse(), c2w1.inverse(), 0).isZero());
}

// The simulator skews a vertical edge by the yaw during the readout; moved to the middle row, each
// row's edge is back where the global shutter had it.
TEST(RollingShutter, TheCorrectionPutsASkewedEdgeBackWhereTheMiddleRowSawIt) {
    sim::EffectSettings settings;
    settings.exposure_s = 0;
    settings.noise_sigma = 0;
    settings.rolling_shutter_s = kReadout;
    sim::CameraEffects effects(kCamera, settings, 1);
    cv::Mat image(480, 640, CV_8UC3, cv::Scalar::all(40));
    image.colRange(320, 640).setTo(cv::Scalar::all(220));
    const Eigen::Vector3d w(0.3, 2.0, 0);  // a yaw with some pitch, rad/s
    effects.apply(image, w, 0, 0);
    const camera::RollingShutter shutter(kReadout, 480);
    double worst_before = 0, worst_after = 0;
    for (int y = 20; y < 480; y += 40) {
        const auto* row = image.ptr<cv::Vec3b>(y);
        int x = 100;
        while (x < 639 && !(row[x][0] < 130 && row[x + 1][0] >= 130))
            ++x;
        ASSERT_LT(x, 639) << "no edge in row " << y;
        const double edge = x + (130.0 - row[x][0]) / (row[x + 1][0] - row[x][0]);  // sub-pixel
        const Eigen::Vector2d fixed = camera::to_middle_row(kCamera, {edge, y}, shutter.row_time(y), w);
        worst_before = std::max(worst_before, std::abs(edge - 319.5));
        worst_after = std::max(worst_after, std::abs(fixed.x() - 319.5));
    }
    EXPECT_GT(worst_before, 12.0);  // 500 px * 2 rad/s * 15 ms
    EXPECT_LT(worst_after, 0.6);
}

// The image as read through a barrel lens and a rolling shutter, against the ideal pixels: the two
// directions undo each other, the correction is as large as the skew, and with neither lens nor
// shutter nothing moves at all.
TEST(ImageModel, TheImageAsReadAndTheIdealPixelsMapBothWays) {
    const camera::PinholeCamera lens(500, 500, 320, 240, 640, 480, {-0.3, 0.08, 0, 0, 0});
    const camera::ImageModel model(lens, camera::RollingShutter(kReadout, 480));
    const Eigen::Vector3d w(0.3, -2.0, 0.2);
    double worst = 0, largest_move = 0;
    for (double y = 10; y < 480; y += 47) {
        for (double x = 10; x < 640; x += 61) {
            const Eigen::Vector2d image(x, y);
            const Eigen::Vector2d ideal = model.to_ideal(image, w);
            worst = std::max(worst, (model.to_image(ideal, w) - image).norm());
            // The shutter's part alone: against the same pixel through the lens only.
            const Eigen::Vector2d lens_only = lens.undistorted_pixel(image);
            largest_move = std::max(largest_move, (ideal - lens_only).norm());
        }
    }
    EXPECT_LT(worst, 1e-3);
    EXPECT_GT(largest_move, 12.0);
    EXPECT_FALSE(model.identity());
    const camera::ImageModel ideal_camera(kCamera, camera::RollingShutter());
    EXPECT_TRUE(ideal_camera.identity());
    EXPECT_EQ(ideal_camera.to_ideal({123.25, 45.5}, w), Eigen::Vector2d(123.25, 45.5));
    EXPECT_EQ(ideal_camera.to_image({123.25, 45.5}, w), Eigen::Vector2d(123.25, 45.5));
}

}  // namespace
}  // namespace blindnav
