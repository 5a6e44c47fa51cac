// The Sim(3) pose graph that loop closing uses: a drifted chain of keyframes around a loop, with the
// loop edge's truth, must come back to the true poses; a consistent graph must not move.
#include <gtest/gtest.h>

#include <cmath>

#include "core/optimize/pose_graph.hpp"

namespace blindnav::optimize {
namespace {

// World-to-camera poses of a camera walking a circle of radius 5 (40 keyframes), facing along it.
std::vector<Sim3> circle(int n) {
    std::vector<Sim3> poses;
    for (int k = 0; k < n; ++k) {
        const double a = 2 * M_PI * k / n;
        const Eigen::Vector3d centre(5 * std::cos(a), 0, 5 * std::sin(a));
        const Eigen::Matrix3d camera_to_world =
            Eigen::AngleAxisd(-a, Eigen::Vector3d::UnitY()).toRotationMatrix();
        Sim3 s;
        s.rotation = camera_to_world.transpose();
        s.translation = -(s.rotation * centre);
        poses.push_back(s);
    }
    return poses;
}

double centre_error(const Sim3& estimate, const Sim3& truth) {
    // A camera centre is where the world-to-camera transform sends to the origin.
    const Eigen::Vector3d ce = estimate.inverse().apply(Eigen::Vector3d::Zero());
    const Eigen::Vector3d ct = truth.inverse().apply(Eigen::Vector3d::Zero());
    return (ce - ct).norm();
}

TEST(PoseGraph, ALoopEdgeRemovesAccumulatedDrift) {
    const int n = 40;
    const std::vector<Sim3> truth = circle(n);
    // Odometry with a small bias in heading and scale at every step (as monocular drift is).
    std::vector<PoseGraphEdge> edges;
    std::vector<Sim3> drifted{truth[0]};
    Sim3 bias;
    bias.rotation = Eigen::AngleAxisd(0.01, Eigen::Vector3d::UnitY()).toRotationMatrix();
    bias.scale = 1.01;
    for (int k = 1; k < n; ++k) {
        const Sim3 measured = bias * (truth[k] * truth[k - 1].inverse());  // S_k * S_{k-1}^-1
        edges.push_back({static_cast<std::size_t>(k), static_cast<std::size_t>(k - 1), measured, 1.0});
        drifted.push_back(measured * drifted.back());
    }
    const double before = centre_error(drifted[n - 1], truth[n - 1]);
    ASSERT_GT(before, 1.0);  // the drift is large: metres over the 31 m loop
    // The loop: the last keyframe as seen from the first (the place was recognized).
    edges.push_back({static_cast<std::size_t>(n - 1), 0, truth[n - 1] * truth[0].inverse(), 1.0});
    std::vector<Sim3> poses = drifted;
    ASSERT_TRUE(optimize_pose_graph(poses, edges, 0, 50));
    double worst = 0;
    for (int k = 0; k < n; ++k) {
        worst = std::max(
            worst, centre_error(poses[static_cast<std::size_t>(k)], truth[static_cast<std::size_t>(k)]));
        const Eigen::Matrix3d& r = poses[static_cast<std::size_t>(k)].rotation;
        EXPECT_LT((r * r.transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-9);  // still a rotation
        EXPECT_NEAR(r.determinant(), 1.0, 1e-9);
    }
    EXPECT_LT(centre_error(poses[n - 1], truth[n - 1]), 0.1 * before);
    EXPECT_LT(worst, 0.25 * before);                   // spread along the loop, not torn at its end
    EXPECT_EQ(centre_error(poses[0], truth[0]), 0.0);  // the anchor stays
}

TEST(PoseGraph, AConsistentGraphStaysPut) {
    const std::vector<Sim3> truth = circle(12);
    std::vector<PoseGraphEdge> edges;
    for (std::size_t k = 1; k < truth.size(); ++k)
        edges.push_back({k, k - 1, truth[k] * truth[k - 1].inverse(), 1.0});
    edges.push_back({11, 0, truth[11] * truth[0].inverse(), 1.0});
    std::vector<Sim3> poses = truth;
    ASSERT_TRUE(optimize_pose_graph(poses, edges, 0));
    for (std::size_t k = 0; k < truth.size(); ++k) {
        EXPECT_LT(centre_error(poses[k], truth[k]), 1e-9);
        EXPECT_NEAR(poses[k].scale, 1.0, 1e-9);
    }
    std::vector<Sim3> none;
    EXPECT_FALSE(optimize_pose_graph(none, edges, 0));
    EXPECT_FALSE(optimize_pose_graph(poses, edges, 99));
}

}  // namespace
}  // namespace blindnav::optimize
