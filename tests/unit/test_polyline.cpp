#include "core/geometry/polyline.hpp"

#include <gtest/gtest.h>

#include "core/geometry/ground_plane.hpp"

namespace blindnav::geometry {
namespace {

TEST(Polyline, ProjectsOntoSegmentsNotVertices) {
    const Polyline2d line({{0, 0}, {0, 10}});
    const PolylineProjection p = line.project({0.5, 4.0});
    EXPECT_DOUBLE_EQ(p.distance, 0.5);
    EXPECT_DOUBLE_EQ(p.arc_length, 4.0);
    // Facing +z, +x is on the left (the right hand points to -x).
    EXPECT_DOUBLE_EQ(p.signed_offset, -0.5);
    EXPECT_DOUBLE_EQ(line.project({-0.3, 2.0}).signed_offset, 0.3);
}

TEST(Polyline, LengthPointAtAndDirection) {
    const Polyline2d line({{0, 0}, {3, 0}, {3, 4}});
    EXPECT_DOUBLE_EQ(line.length(), 7.0);
    EXPECT_TRUE(line.point_at(5.0).isApprox(Eigen::Vector2d(3, 2)));
    EXPECT_TRUE(line.point_at(100).isApprox(Eigen::Vector2d(3, 4)));
    EXPECT_TRUE(line.direction_at(1.0).isApprox(Eigen::Vector2d(1, 0)));
    EXPECT_TRUE(line.direction_at(6.0).isApprox(Eigen::Vector2d(0, 1)));
}

TEST(Polyline, ProjectWithinKeepsToTheWindow) {
    // A loop: the end passes the start.
    const Polyline2d loop({{0, 0}, {0, 4}, {-4, 4}, {-4, 0}, {0, 0}});
    EXPECT_NEAR(loop.project_within({-0.2, 0.1}, 14, 16).arc_length, 15.8, 1e-9);
    EXPECT_NEAR(loop.project_within({-0.2, 0.1}, 0, 2).arc_length, 0.1, 1e-9);
}

TEST(Polyline, RdpKeepsCornersAndEnds) {
    std::vector<Eigen::Vector2d> pts;
    for (int i = 0; i <= 50; ++i)
        pts.emplace_back(0, 0.1 * i + (i % 2) * 0.001);
    for (int i = 1; i <= 50; ++i)
        pts.emplace_back(-0.1 * i, 5.0);
    const auto simple = simplify_rdp(pts, 0.05);
    ASSERT_EQ(simple.size(), 3u);
    EXPECT_TRUE(simple[1].isApprox(Eigen::Vector2d(0, 5.0)));
}

TEST(GroundPlane, SignedAngleIsPositiveToTheRight) {
    const Eigen::Vector2d forward(0, 1);
    EXPECT_NEAR(signed_angle_right(forward, right_of(forward)), M_PI / 2, 1e-12);
    EXPECT_NEAR(signed_angle_right(forward, {-1, 1}), M_PI / 4, 1e-12);  // -x is right when facing +z
    EXPECT_NEAR(signed_angle_right(forward, {1, 1}), -M_PI / 4, 1e-12);
}

TEST(GroundPlane, LookRotationIsARotationWithYDown) {
    const Eigen::Matrix3d r = look_rotation({0.3, -0.1, 0.9});
    EXPECT_LT((r.transpose() * r - Eigen::Matrix3d::Identity()).norm(), 1e-12);
    EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
    EXPECT_LT(r.col(1).y(), 0);           // camera y points down
    EXPECT_NEAR(r.col(0).y(), 0, 1e-12);  // no roll
}

}  // namespace
}  // namespace blindnav::geometry
