#include "core/io/trajectory_io.hpp"

#include <fstream>
#include <random>

#include <gtest/gtest.h>

#include "core/common/error.hpp"
#include "tests/support/test_support.hpp"

namespace blindnav::io {
namespace {

Trajectory random_trajectory(int n, unsigned seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> g(0, 1);
    Trajectory t;
    for (int i = 0; i < n; ++i) {
        StampedPose p;
        p.t = 1000.0 + 0.033 * i;
        Eigen::Quaterniond q(g(rng), g(rng), g(rng), g(rng));
        p.camera_to_world.linear() = q.normalized().toRotationMatrix();
        p.camera_to_world.translation() = Eigen::Vector3d(g(rng), g(rng), g(rng)) * 10;
        t.push_back(p);
    }
    return t;
}

void expect_close(const Trajectory& a, const Trajectory& b, double tol) {
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
        EXPECT_NEAR(a[i].t, b[i].t, 1e-9);
        EXPECT_LT((a[i].camera_to_world.matrix() - b[i].camera_to_world.matrix()).cwiseAbs().maxCoeff(), tol);
        // A rotation stays a rotation.
        const Eigen::Matrix3d r = b[i].camera_to_world.linear();
        EXPECT_LT((r.transpose() * r - Eigen::Matrix3d::Identity()).norm(), 1e-8);
        EXPECT_NEAR(r.determinant(), 1.0, 1e-8);
    }
}

TEST(TrajectoryIo, TumRoundTripIsIdentical) {
    test::TempDir dir;
    const Trajectory t = random_trajectory(50, 1);
    write_tum(dir.file("a.txt"), t);
    const Trajectory back = read_trajectory(dir.file("a.txt"));
    expect_close(t, back, 1e-8);
    write_tum(dir.file("b.txt"), back);
    EXPECT_EQ(test::read_file(dir.file("a.txt")), test::read_file(dir.file("b.txt")));
}

TEST(TrajectoryIo, KittiRoundTripIsIdentical) {
    test::TempDir dir;
    const Trajectory t = random_trajectory(50, 2);
    write_kitti(dir.file("poses.txt"), t, dir.file("times.txt"));
    const Trajectory back = read_trajectory(dir.file("poses.txt"));  // finds times.txt beside it
    expect_close(t, back, 1e-8);
    write_kitti(dir.file("poses2.txt"), back, dir.file("times2.txt"));
    EXPECT_EQ(test::read_file(dir.file("poses.txt")), test::read_file(dir.file("poses2.txt")));
    EXPECT_EQ(test::read_file(dir.file("times.txt")), test::read_file(dir.file("times2.txt")));
}

TEST(TrajectoryIo, EurocRoundTripIsIdentical) {
    test::TempDir dir;
    const Trajectory t = random_trajectory(50, 3);
    write_euroc(dir.file("gt.csv"), t);
    const Trajectory back = read_trajectory(dir.file("gt.csv"));
    expect_close(t, back, 1e-8);
    write_euroc(dir.file("gt2.csv"), back);
    EXPECT_EQ(test::read_file(dir.file("gt.csv")), test::read_file(dir.file("gt2.csv")));
}

TEST(TrajectoryIo, ReadsKnownValuesInEachForm) {
    test::TempDir dir;
    // 90 degrees about z: qz = qw = sqrt(1/2).
    std::ofstream(dir.file("t.txt")) << "# comment\n1.5 1 2 3 0 0 0.7071067811865476 0.7071067811865476\n";
    std::ofstream(dir.file("k.txt")) << "0 -1 0 1 1 0 0 2 0 0 1 3\n";
    std::ofstream(dir.file("e.csv")) << "#timestamp,px,py,pz,qw,qx,qy,qz,vx\n1500000000,1,2,3,0."
                                        "7071067811865476,0,0,0.7071067811865476,9\n";
    for (const char* name : {"t.txt", "k.txt", "e.csv"}) {
        const Trajectory t = read_trajectory(dir.file(name));
        ASSERT_EQ(t.size(), 1u) << name;
        EXPECT_LT((t[0].camera_to_world.translation() - Eigen::Vector3d(1, 2, 3)).norm(), 1e-12) << name;
        const Eigen::Vector3d x_axis = t[0].camera_to_world.linear() * Eigen::Vector3d::UnitX();
        EXPECT_LT((x_axis - Eigen::Vector3d::UnitY()).norm(), 1e-9) << name;
    }
    EXPECT_DOUBLE_EQ(read_trajectory(dir.file("t.txt"))[0].t, 1.5);
    EXPECT_DOUBLE_EQ(read_trajectory(dir.file("e.csv"))[0].t, 1.5);
    EXPECT_DOUBLE_EQ(read_trajectory(dir.file("k.txt"))[0].t, 0.0);  // no times file: index
}

TEST(TrajectoryIo, BadInputsAreClearErrors) {
    test::TempDir dir;
    auto expect_error = [&](const std::string& text, const std::string& needle) {
        std::ofstream(dir.file("bad.txt")) << text;
        try {
            read_trajectory(dir.file("bad.txt"));
            FAIL() << "accepted: " << text;
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
        }
    };
    expect_error("0 1 2 3 0 0 0 0\n", "zero length");
    expect_error("0 1 2 3 0 0 0 2\n", "unit length");
    expect_error("0 1 2 3 0 0 0 1\n1 1 2 x 0 0 0 1\n", "bad.txt:2");
    expect_error("0 1 2\n", "neither TUM");
    expect_error("2 0 0 1 0 1 0 2 0 0 1 3\n", "not a rotation");
    expect_error("0 1 2 3 0 0 0 nan\n", "not a number");
    expect_error("", "empty");
    EXPECT_THROW(read_trajectory(dir.file("nope.txt")), Error);
}

TEST(TrajectoryIo, SharedKittiPosesMatchTheTumCopy) {
    const auto dir = test::shared_path("data/kitti07_first160");
    if (dir.empty())
        GTEST_SKIP() << "shared/data/kitti07_first160 is absent: skipping";
    const Trajectory kitti = read_trajectory((dir / "poses.txt").string());
    const Trajectory tum = read_trajectory((dir / "groundtruth_tum.txt").string());
    ASSERT_EQ(kitti.size(), 160u);
    ASSERT_EQ(tum.size(), 160u);
    for (std::size_t i = 0; i < kitti.size(); ++i) {
        EXPECT_NEAR(kitti[i].t, tum[i].t, 1e-6);
        EXPECT_LT((kitti[i].camera_to_world.translation() - tum[i].camera_to_world.translation()).norm(),
                  1e-5);
        EXPECT_LT((kitti[i].camera_to_world.linear() - tum[i].camera_to_world.linear()).norm(), 1e-5);
    }
}

}  // namespace
}  // namespace blindnav::io
