#include "core/camera/pinhole_camera.hpp"

#include <random>

#include <gtest/gtest.h>

namespace blindnav::camera {
namespace {

TEST(PinholeCamera, ProjectsWithoutDistortion) {
    const PinholeCamera cam(500, 510, 320, 240, 640, 480);
    const Eigen::Vector2d px = cam.project({0.2, -0.1, 2.0});
    EXPECT_DOUBLE_EQ(px.x(), 320 + 500 * 0.1);
    EXPECT_DOUBLE_EQ(px.y(), 240 - 510 * 0.05);
}

TEST(PinholeCamera, UndistortInvertsDistort) {
    Distortion d{-0.28, 0.07, 0.0002, 0.00002, 0.0};
    const PinholeCamera cam(458, 457, 367, 248, 752, 480, d);
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(0, 752), v(0, 480);
    for (int i = 0; i < 500; ++i) {
        const Eigen::Vector2d pixel(u(rng), v(rng));
        const Eigen::Vector2d xn = cam.undistort_pixel(pixel);
        const Eigen::Vector2d back = cam.project({xn.x(), xn.y(), 1.0});
        EXPECT_LT((back - pixel).norm(), 1e-6) << pixel.transpose();
    }
}

}  // namespace
}  // namespace blindnav::camera
