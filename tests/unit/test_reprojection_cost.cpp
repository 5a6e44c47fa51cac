// The bundle adjustment's hand-written Jacobians against Ceres' automatic differentiation of the
// same residual: any slip in the rotation's left Jacobian or the projection's shows here.
#include <cmath>
#include <random>

#include <ceres/ceres.h>
#include <gtest/gtest.h>

#include "core/optimize/reprojection_cost.hpp"

namespace blindnav::optimize {
namespace {

struct Evaluation {
    double residual[2];
    double pose_jacobian[12];
    double point_jacobian[6];
};

Evaluation evaluate(const ceres::CostFunction& f, const double* pose, const double* point) {
    Evaluation e{};
    const double* parameters[2] = {pose, point};
    double* jacobians[2] = {e.pose_jacobian, e.point_jacobian};
    EXPECT_TRUE(f.Evaluate(parameters, e.residual, jacobians));
    return e;
}

// Compares both forms at one pose and point; returns the largest Jacobian difference relative to
// the largest entry.
double compare(const double* pose, const double* point, double u, double v) {
    const double fx = 520, fy = 515, cx = 319.5, cy = 239.5, w = 1 / 1.2;
    const ceres::AutoDiffCostFunction<ReprojectionCost, 2, 6, 3> automatic(
        new ReprojectionCost(u, v, w, fx, fy, cx, cy));
    const ReprojectionCostFunction analytic(u, v, w, fx, fy, cx, cy);
    const Evaluation a = evaluate(automatic, pose, point), b = evaluate(analytic, pose, point);
    EXPECT_NEAR(a.residual[0], b.residual[0], 1e-9 * (1 + std::abs(a.residual[0])));
    EXPECT_NEAR(a.residual[1], b.residual[1], 1e-9 * (1 + std::abs(a.residual[1])));
    double scale = 1e-12, diff = 0;
    for (int i = 0; i < 12; ++i) {
        scale = std::max(scale, std::abs(a.pose_jacobian[i]));
        diff = std::max(diff, std::abs(a.pose_jacobian[i] - b.pose_jacobian[i]));
    }
    for (int i = 0; i < 6; ++i) {
        scale = std::max(scale, std::abs(a.point_jacobian[i]));
        diff = std::max(diff, std::abs(a.point_jacobian[i] - b.point_jacobian[i]));
    }
    return diff / scale;
}

TEST(ReprojectionCostFunction, JacobiansMatchAutomaticDifferentiation) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> unit(-1, 1);
    int compared = 0;
    for (int trial = 0; trial < 2000; ++trial) {
        // Rotation angles from zero to near pi, including tiny ones where series are used.
        const double angle =
            trial % 4 == 0 ? std::pow(10.0, -9 + 8 * (unit(rng) + 1) / 2) : 3.1 * (unit(rng) + 1) / 2;
        double axis[3] = {unit(rng), unit(rng), unit(rng)};
        const double n = std::sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
        double pose[6] = {angle * axis[0] / n, angle * axis[1] / n, angle * axis[2] / n,
                          unit(rng),           unit(rng),           unit(rng)};
        // A point in front of the camera: chosen in the camera, mapped back to the world.
        const double pc[3] = {2 * unit(rng), 1.5 * unit(rng), 0.5 + 4 * (unit(rng) + 1)};
        double shifted[3] = {pc[0] - pose[3], pc[1] - pose[4], pc[2] - pose[5]};
        const double inverse[3] = {-pose[0], -pose[1], -pose[2]};
        double point[3];
        ceres::AngleAxisRotatePoint(inverse, shifted, point);
        const double relative = compare(pose, point, 300 + 40 * unit(rng), 250 + 40 * unit(rng));
        EXPECT_LT(relative, 1e-7) << "trial " << trial << " angle " << angle;
        ++compared;
    }
    EXPECT_EQ(compared, 2000);
}

TEST(ReprojectionCostFunction, ZeroRotationAndPointsBehindTheCamera) {
    const double identity[6] = {0, 0, 0, 0.1, -0.2, 0.3};
    const double ahead[3] = {0.4, -0.3, 3.0};
    EXPECT_LT(compare(identity, ahead, 320, 240), 1e-9);
    // Behind: both forms give the same constant residual and no gradient.
    const double behind[3] = {0.4, -0.3, -3.0};
    const ReprojectionCostFunction analytic(320, 240, 0.5, 520, 515, 319.5, 239.5);
    const Evaluation e = evaluate(analytic, identity, behind);
    EXPECT_DOUBLE_EQ(e.residual[0], 0.5 * kBehindResidual);
    EXPECT_DOUBLE_EQ(e.residual[1], 0.5 * kBehindResidual);
    for (double j : e.pose_jacobian)
        EXPECT_EQ(j, 0.0);
    for (double j : e.point_jacobian)
        EXPECT_EQ(j, 0.0);
    EXPECT_LT(compare(identity, behind, 320, 240), 1e-12);
}

}  // namespace
}  // namespace blindnav::optimize
