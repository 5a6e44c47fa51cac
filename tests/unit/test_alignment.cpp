#include "core/eval/alignment.hpp"

#include <random>

#include <gtest/gtest.h>

#include "core/common/error.hpp"

namespace blindnav::eval {
namespace {

Sim3 known_sim3() {
    Sim3 s;
    s.scale = 0.37;
    s.rotation = Eigen::AngleAxisd(1.1, Eigen::Vector3d(0.3, -0.5, 0.8).normalized()).toRotationMatrix();
    s.translation = Eigen::Vector3d(4.0, -2.5, 7.0);
    return s;
}

std::vector<Eigen::Vector3d> random_points(int n, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-20, 20);
    std::vector<Eigen::Vector3d> pts;
    for (int i = 0; i < n; ++i)
        pts.emplace_back(u(rng), u(rng), u(rng) * 0.2);
    return pts;
}

double cost(const Sim3& s, const std::vector<Eigen::Vector3d>& src, const std::vector<Eigen::Vector3d>& dst) {
    double c = 0;
    for (std::size_t i = 0; i < src.size(); ++i)
        c += (dst[i] - s.apply(src[i])).squaredNorm();
    return c;
}

TEST(Alignment, RecoversAKnownSim3Exactly) {
    const auto target = random_points(100, 1);
    const Sim3 truth = known_sim3();
    std::vector<Eigen::Vector3d> source;
    for (const auto& p : target)
        source.push_back(truth.inverse().apply(p));
    const Sim3 s = align_points(source, target, AlignMode::sim3);
    EXPECT_NEAR(s.scale, truth.scale, 1e-12);
    EXPECT_LT((s.rotation - truth.rotation).norm(), 1e-12);
    EXPECT_LT((s.translation - truth.translation).norm(), 1e-10);
    EXPECT_NEAR(s.rotation.determinant(), 1.0, 1e-12);
}

TEST(Alignment, Se3KeepsScaleAtOne) {
    const auto target = random_points(50, 2);
    Sim3 truth = known_sim3();
    truth.scale = 1.0;
    std::vector<Eigen::Vector3d> source;
    for (const auto& p : target)
        source.push_back(truth.inverse().apply(p));
    const Sim3 s = align_points(source, target, AlignMode::se3);
    EXPECT_DOUBLE_EQ(s.scale, 1.0);
    EXPECT_LT((s.rotation - truth.rotation).norm(), 1e-12);
}

// Optimality is checked independently of the implementation: any small change of the returned
// transform must not lower the squared error.
TEST(Alignment, ResultIsALeastSquaresMinimum) {
    const auto target = random_points(60, 3);
    std::mt19937 rng(4);
    std::normal_distribution<double> noise(0, 0.3);
    std::vector<Eigen::Vector3d> source;
    for (const auto& p : target) {
        source.push_back(known_sim3().inverse().apply(p) +
                         Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
    }
    const Sim3 best = align_points(source, target, AlignMode::sim3);
    const double c0 = cost(best, source, target);
    for (int axis = 0; axis < 3; ++axis) {
        for (double eps : {-1e-3, 1e-3}) {
            Sim3 r = best;
            r.rotation =
                Eigen::AngleAxisd(eps, Eigen::Vector3d::Unit(axis)).toRotationMatrix() * best.rotation;
            EXPECT_GE(cost(r, source, target), c0);
            Sim3 t = best;
            t.translation[axis] += eps;
            EXPECT_GE(cost(t, source, target), c0);
        }
    }
    for (double f : {0.999, 1.001}) {
        Sim3 s = best;
        s.scale *= f;
        EXPECT_GE(cost(s, source, target), c0);
    }
}

TEST(Alignment, TooFewPointsIsAnError) {
    const std::vector<Eigen::Vector3d> two = {{0, 0, 0}, {1, 0, 0}};
    EXPECT_THROW(align_points(two, two, AlignMode::sim3), Error);
    EXPECT_NO_THROW(align_points(two, two, AlignMode::none));
}

}  // namespace
}  // namespace blindnav::eval
