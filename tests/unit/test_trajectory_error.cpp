#include "core/eval/trajectory_error.hpp"

#include <random>

#include <gtest/gtest.h>

#include "core/common/error.hpp"
#include "tests/support/test_support.hpp"

namespace blindnav::eval {
namespace {

// A smooth walk in the plane with gentle yaw, 10 Hz.
io::Trajectory walk(int n) {
    io::Trajectory t;
    for (int i = 0; i < n; ++i) {
        io::StampedPose p;
        p.t = 0.1 * i;
        const double yaw = 0.02 * i;
        p.camera_to_world.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()).toRotationMatrix();
        p.camera_to_world.translation() =
            Eigen::Vector3d(std::sin(0.05 * i) * 3, 0.1 * std::cos(0.3 * i), 0.12 * i);
        t.push_back(p);
    }
    return t;
}

io::Trajectory transformed(const io::Trajectory& t, const Sim3& s) {
    io::Trajectory out = t;
    for (auto& p : out)
        p.camera_to_world = s.apply(p.camera_to_world);
    return out;
}

TEST(ErrorStats, Summaries) {
    const ErrorStats s = summarize({3, 1, 2, 4});
    EXPECT_DOUBLE_EQ(s.mean, 2.5);
    EXPECT_DOUBLE_EQ(s.median, 2.5);
    EXPECT_DOUBLE_EQ(s.max, 4);
    EXPECT_DOUBLE_EQ(s.min, 1);
    EXPECT_DOUBLE_EQ(s.rmse, std::sqrt(30.0 / 4));
    EXPECT_EQ(s.count, 4u);
}

TEST(ErrorStats, PercentilesPickTheValueAtTheRoundedRank) {
    // Unsorted on purpose; ranks of the sorted 1..10 are 0..9.
    const std::vector<double> v{7, 3, 10, 1, 9, 2, 8, 5, 4, 6};
    EXPECT_EQ(percentile(v, 0.0), 1);
    EXPECT_EQ(percentile(v, 0.5), 6);    // rank 4.5 rounds up: the upper middle value
    EXPECT_EQ(percentile(v, 0.95), 10);  // rank 8.55 -> 9
    EXPECT_EQ(percentile(v, 1.0), 10);
    EXPECT_EQ(percentile({4, 1, 2}, 0.5), 2);
    EXPECT_EQ(percentile({5}, 0.95), 5);
    EXPECT_THROW(percentile({}, 0.5), Error);
}

TEST(Ate, KnownSim3IsRecoveredAndErrorIsZero) {
    const io::Trajectory gt = walk(200);
    Sim3 s;
    s.scale = 2.7;
    s.rotation = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
    s.translation = Eigen::Vector3d(-1, 5, 2);
    const AteResult r = absolute_trajectory_error(gt, transformed(gt, s), {});
    EXPECT_LT(r.stats.rmse, 1e-9);
    EXPECT_NEAR(r.alignment.scale, 1.0 / 2.7, 1e-12);
    EXPECT_EQ(r.pairs.size(), 200u);
}

TEST(Ate, NoiseGivesTheExpectedRmse) {
    const io::Trajectory gt = walk(2000);
    io::Trajectory est = gt;
    std::mt19937 rng(7);
    std::normal_distribution<double> g(0, 0.01);
    for (auto& p : est)
        p.camera_to_world.translation() += Eigen::Vector3d(g(rng), g(rng), g(rng));
    const AteResult r = absolute_trajectory_error(gt, est, {.align = AlignMode::se3});
    // Isotropic 1 cm noise per axis: rmse = sqrt(3) cm, alignment absorbs a negligible part.
    EXPECT_NEAR(r.stats.rmse, 0.01 * std::sqrt(3.0), 0.0007);
}

TEST(Ate, ConstantOffsetWithoutAlignment) {
    const io::Trajectory gt = walk(50);
    io::Trajectory est = gt;
    for (auto& p : est)
        p.camera_to_world.translation() += Eigen::Vector3d(0.3, 0, 0.4);
    const AteResult r = absolute_trajectory_error(gt, est, {.align = AlignMode::none});
    EXPECT_NEAR(r.stats.rmse, 0.5, 1e-12);
    EXPECT_NEAR(r.stats.max, 0.5, 1e-12);
    EXPECT_LT(absolute_trajectory_error(gt, est, {.align = AlignMode::se3}).stats.rmse, 1e-9);
}

TEST(Association, PairsWithinTheWindowOnly) {
    const io::Trajectory gt = walk(100);
    io::Trajectory est;
    for (std::size_t i = 0; i < gt.size(); i += 2) {
        io::StampedPose p = gt[i];
        p.t += 0.005;
        est.push_back(p);
    }
    EXPECT_EQ(associate(gt, est, 0.02).size(), 50u);
    EXPECT_EQ(associate(gt, est, 0.001).size(), 0u);
    io::Trajectory late = est;
    for (auto& p : late)
        p.t += 0.04;
    EXPECT_THROW(absolute_trajectory_error(gt, late, {}), Error);
}

TEST(Rpe, SingleJumpShowsInOnePair) {
    io::Trajectory gt;
    for (int i = 0; i < 20; ++i) {
        io::StampedPose p;
        p.t = i;
        p.camera_to_world.translation() = Eigen::Vector3d(i, 0, 0);
        gt.push_back(p);
    }
    io::Trajectory est = gt;
    for (int i = 10; i < 20; ++i)
        est[i].camera_to_world.translation().y() += 0.1;
    const RpeResult r = relative_pose_error(gt, est, {.align = AlignMode::none, .max_dt = 0.01, .delta = 1});
    EXPECT_EQ(r.translation.count, 19u);
    EXPECT_NEAR(r.translation.max, 0.1, 1e-12);
    EXPECT_NEAR(r.translation.mean, 0.1 / 19, 1e-12);
    EXPECT_NEAR(r.rotation_deg.max, 0.0, 1e-9);
    // Per metre: pairs 1 m apart are the same pairs here.
    const RpeResult m = relative_pose_error(
        gt, est, {.align = AlignMode::none, .max_dt = 0.01, .delta = 1, .unit = DeltaUnit::metres});
    EXPECT_EQ(m.translation.count, 19u);
    const RpeResult five = relative_pose_error(
        gt, est, {.align = AlignMode::none, .max_dt = 0.01, .delta = 5, .unit = DeltaUnit::metres});
    EXPECT_EQ(five.translation.count, 15u);
    EXPECT_NEAR(five.translation.max, 0.1, 1e-12);
}

TEST(Rpe, RotationErrorInDegrees) {
    io::Trajectory gt = walk(10);
    io::Trajectory est = gt;
    for (std::size_t i = 5; i < est.size(); ++i) {
        est[i].camera_to_world.linear() = est[i].camera_to_world.linear() *
                                          Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    }
    const RpeResult r = relative_pose_error(gt, est, {.align = AlignMode::none, .max_dt = 0.01});
    EXPECT_NEAR(r.rotation_deg.max, 0.1 * 180 / M_PI, 1e-6);
}

TEST(Ate, SharedKittiGroundTruthAgainstItselfAndATransformedCopy) {
    const auto path = test::shared_path("data/kitti07_first160/groundtruth_tum.txt");
    if (path.empty())
        GTEST_SKIP() << "shared/data/kitti07_first160 is absent: skipping";
    const io::Trajectory gt = io::read_trajectory(path.string());
    const AteResult self = absolute_trajectory_error(gt, gt, {});
    EXPECT_LT(self.stats.rmse, 1e-9);
    EXPECT_NEAR(self.alignment.scale, 1.0, 1e-12);
    Sim3 s;
    s.scale = 0.05;
    s.rotation = Eigen::AngleAxisd(-2.0, Eigen::Vector3d(0.2, 1, 0.1).normalized()).toRotationMatrix();
    s.translation = Eigen::Vector3d(3, 1, -4);
    const AteResult r = absolute_trajectory_error(gt, transformed(gt, s), {});
    EXPECT_LT(r.stats.rmse, 1e-9);
    EXPECT_NEAR(r.alignment.scale, 20.0, 1e-9);
    EXPECT_LT((r.alignment.rotation - s.rotation.transpose()).norm(), 1e-9);
}

}  // namespace
}  // namespace blindnav::eval
