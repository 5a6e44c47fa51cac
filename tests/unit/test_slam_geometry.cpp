// Geometry solvers of the SLAM core against exact synthetic truth: triangulation, two-view
// initialization (and its refusal of a pure rotation), pose-only optimization with outliers, and
// bundle adjustment from perturbed starts, also when asked to stop before its first step.
#include <algorithm>
#include <atomic>
#include <random>

#include <gtest/gtest.h>

#include "core/camera/pinhole_camera.hpp"
#include "core/optimize/bundle_adjuster.hpp"
#include "core/optimize/pose_optimizer.hpp"
#include "core/solve/triangulation.hpp"
#include "core/solve/two_view_initializer.hpp"

namespace blindnav {
namespace {

const camera::PinholeCamera kCamera(525, 525, 319.5, 239.5, 640, 480);

Eigen::Vector2d project(const Eigen::Isometry3d& world_to_camera, const Eigen::Vector3d& p) {
    const Eigen::Vector3d c = world_to_camera * p;
    return {kCamera.fx() * c.x() / c.z() + kCamera.cx(), kCamera.fy() * c.y() / c.z() + kCamera.cy()};
}

Eigen::Isometry3d pose(double yaw_deg, const Eigen::Vector3d& centre) {
    Eigen::Isometry3d camera_to_world = Eigen::Isometry3d::Identity();
    camera_to_world.linear() =
        Eigen::AngleAxisd(yaw_deg * M_PI / 180, Eigen::Vector3d::UnitY()).toRotationMatrix();
    camera_to_world.translation() = centre;
    return camera_to_world.inverse();
}

double rotation_error_deg(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
    return Eigen::AngleAxisd(a.transpose() * b).angle() * 180 / M_PI;
}

// A cloud of points 3-10 m in front of the origin camera.
std::vector<Eigen::Vector3d> cloud(int n, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1, 1);
    std::vector<Eigen::Vector3d> out;
    for (int i = 0; i < n; ++i) {
        const double z = 3 + 3.5 * (u(rng) + 1);
        out.emplace_back(u(rng) * 0.5 * z, u(rng) * 0.4 * z, z);
    }
    return out;
}

// Features of the points that two views see, matched one to one, with pixel noise.
struct TwoViews {
    feature::Features f1, f2;
    std::vector<int> matches;
    std::vector<Eigen::Vector3d> truth;  // point of each feature of view 1
};
TwoViews make_two_views(const std::vector<Eigen::Vector3d>& pts, const Eigen::Isometry3d& t2, double noise,
                        unsigned seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> n(0, noise);
    TwoViews v;
    for (const auto& p : pts) {
        const Eigen::Vector2d a = project(Eigen::Isometry3d::Identity(), p) + Eigen::Vector2d(n(rng), n(rng));
        const Eigen::Vector2d b = project(t2, p) + Eigen::Vector2d(n(rng), n(rng));
        if (!kCamera.in_image(a) || !kCamera.in_image(b) || (t2 * p).z() < 0.5)
            continue;
        for (auto* f : {&v.f1, &v.f2}) {
            const Eigen::Vector2d& x = f == &v.f1 ? a : b;
            f->keypoints.emplace_back(static_cast<float>(x.x()), static_cast<float>(x.y()), 31.f, 0.f, 0.f,
                                      0);
            f->undistorted.push_back(x);
            f->descriptors.push_back({});
        }
        v.matches.push_back(static_cast<int>(v.f2.size()) - 1);
        v.truth.push_back(p);
    }
    return v;
}

TEST(Triangulation, RecoversAnExactPointAndRefusesOneBehindTheCamera) {
    const Eigen::Isometry3d t1 = Eigen::Isometry3d::Identity();
    const Eigen::Isometry3d t2 = pose(3, {0.4, 0, 0.1});
    const Eigen::Vector3d p(0.3, -0.2, 5.0);
    const auto x = solve::triangulate_checked(kCamera, t1, t2, project(t1, p), project(t2, p), {});
    ASSERT_TRUE(x.has_value());
    EXPECT_LT((*x - p).norm(), 1e-6);
    // The same pixels with the second camera's baseline reversed put the point behind one of them.
    const Eigen::Vector3d behind(0.3, -0.2, -5.0);
    EXPECT_FALSE(solve::triangulate_checked(kCamera, t1, t2, project(t1, behind), project(t2, behind), {})
                     .has_value());
}

TEST(TwoView, RecoversTheRelativePoseOfAGeneralScene) {
    // A walker's start in a corridor: half a metre sideways and ahead, points 3-10 m away.
    const Eigen::Isometry3d t2 = pose(4, {0.45, 0.02, 0.25});
    const TwoViews v = make_two_views(cloud(600, 1), t2, 0.3, 2);
    std::string reason;
    const auto r = solve::initialize_two_view(kCamera, v.f1, v.f2, v.matches, {}, &reason);
    ASSERT_TRUE(r.has_value()) << reason;
    EXPECT_EQ(r->model, "fundamental");
    // A minimal-sample solution: close, and refined by the bundle adjustment that follows it.
    EXPECT_LT(rotation_error_deg(r->camera2_from_camera1.linear(), t2.linear()), 0.5);
    const double angle =
        std::acos(r->camera2_from_camera1.translation().normalized().dot(t2.translation().normalized()));
    EXPECT_LT(angle * 180 / M_PI, 4.0);
    // Most points triangulated from it: 512 of 551 on x86-64, 485 on aarch64 (rounding differs
    // between the builds, and the sampled model with it).
    EXPECT_GT(r->points.size(), v.truth.size() * 85 / 100)
        << "points " << r->points.size() << " of " << v.truth.size();

    // Two-view bundle adjustment (what the map initializer runs next) reaches the noise floor.
    optimize::BaProblem ba;
    ba.cameras = {{Eigen::Isometry3d::Identity(), true}, {r->camera2_from_camera1, false}};
    for (std::size_t k = 0; k < r->pairs.size(); ++k) {
        ba.points.push_back(r->points[k]);
        ba.observations.push_back(
            {0, k, v.f1.undistorted[static_cast<std::size_t>(r->pairs[k].first)], 1.0, false});
        ba.observations.push_back(
            {1, k, v.f2.undistorted[static_cast<std::size_t>(r->pairs[k].second)], 1.0, false});
    }
    ASSERT_TRUE(optimize::bundle_adjust(kCamera, ba, {.iterations = 20, .robust = true}));
    const Eigen::Isometry3d refined = ba.cameras[1].world_to_camera;
    EXPECT_LT(rotation_error_deg(refined.linear(), t2.linear()), 0.1);
    EXPECT_LT(std::acos(refined.translation().normalized().dot(t2.translation().normalized())) * 180 / M_PI,
              1.5);
    // Points agree with the truth once the unknown scale is fixed by the true baseline.
    const double scale = t2.translation().norm() / refined.translation().norm();
    std::vector<double> rel;
    for (std::size_t k = 0; k < r->pairs.size(); ++k) {
        const Eigen::Vector3d& truth = v.truth[static_cast<std::size_t>(r->pairs[k].first)];
        rel.push_back((ba.points[k] * scale - truth).norm() / truth.norm());
    }
    std::sort(rel.begin(), rel.end());
    EXPECT_LT(rel[rel.size() / 2], 0.03);
}

TEST(TwoView, RecoversThePoseOfAPlanarScene) {
    std::vector<Eigen::Vector3d> wall;  // a wall 4 m ahead: the homography case
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int i = 0; i < 500; ++i)
        wall.emplace_back(2.5 * u(rng), 1.8 * u(rng), 4.0 + 0.5 * u(rng) * 0.01);
    const Eigen::Isometry3d t2 = pose(-3, {-0.35, 0, 0.05});
    const TwoViews v = make_two_views(wall, t2, 0.5, 6);
    std::string reason;
    const auto r = solve::initialize_two_view(kCamera, v.f1, v.f2, v.matches, {}, &reason);
    ASSERT_TRUE(r.has_value()) << reason;
    EXPECT_LT(rotation_error_deg(r->camera2_from_camera1.linear(), t2.linear()), 0.3);
    const double angle =
        std::acos(r->camera2_from_camera1.translation().normalized().dot(t2.translation().normalized()));
    EXPECT_LT(angle * 180 / M_PI, 3.0);
}

TEST(TwoView, RefusesAPureRotation) {
    const Eigen::Isometry3d t2 = pose(6, {0, 0, 0});
    const TwoViews v = make_two_views(cloud(600, 3), t2, 0.5, 4);
    std::string reason;
    EXPECT_FALSE(solve::initialize_two_view(kCamera, v.f1, v.f2, v.matches, {}, &reason).has_value());
    EXPECT_FALSE(reason.empty());
}

TEST(TwoView, RotationResidualIsZeroForATurnAndGrowsWithAStep) {
    const std::vector<Eigen::Vector3d> pts = cloud(400, 7);
    auto residual = [&](const Eigen::Isometry3d& t2) {
        const TwoViews v = make_two_views(pts, t2, 0.0, 8);
        std::vector<Eigen::Vector2d> x1, x2;
        for (std::size_t i = 0; i < v.matches.size(); ++i) {
            x1.push_back(v.f1.undistorted[i]);
            x2.push_back(v.f2.undistorted[static_cast<std::size_t>(v.matches[i])]);
        }
        return solve::rotation_residual_px(kCamera, x1, x2);
    };
    EXPECT_LT(residual(pose(8, {0, 0, 0})), 1e-6);  // any turn is a rotation
    const double small = residual(pose(2, {0, 0, 0.05}));
    const double large = residual(pose(2, {0, 0, 0.5}));
    EXPECT_GT(small, 0.05);
    EXPECT_GT(large, 5 * small);  // about linear in the step for points this far
}

// A walker's first centimetres forward, turning a little: the translation is not yet observable
// and must be refused, whatever a model's decomposition makes of it; half a metre on it is
// recovered, pointing forward. (On a foreign walk 4 cm forward was taken for a step upwards.)
TEST(TwoView, RefusesATinyStepAndRecoversTheWalkFromIt) {
    const std::vector<Eigen::Vector3d> pts = cloud(600, 9);
    std::string reason;
    const TwoViews tiny = make_two_views(pts, pose(0.5, {0, 0, 0.02}), 0.5, 10);
    EXPECT_FALSE(
        solve::initialize_two_view(kCamera, tiny.f1, tiny.f2, tiny.matches, {}, &reason).has_value());
    EXPECT_NE(reason.find("parallax"), std::string::npos) << reason;

    const Eigen::Isometry3d t2 = pose(1.5, {0.02, 0, 0.5});
    const TwoViews walk = make_two_views(pts, t2, 0.5, 11);
    const auto r = solve::initialize_two_view(kCamera, walk.f1, walk.f2, walk.matches, {}, &reason);
    ASSERT_TRUE(r.has_value()) << reason;
    const double angle =
        std::acos(r->camera2_from_camera1.translation().normalized().dot(t2.translation().normalized()));
    EXPECT_LT(angle * 180 / M_PI, 5.0);
    EXPECT_LT(rotation_error_deg(r->camera2_from_camera1.linear(), t2.linear()), 0.5);
}

// A rolling shutter's rows corrected with a rate a share off leave a shear that passes for
// parallax on a fast turn; a map is made only once the miss outgrows that share of the skew.
TEST(TwoView, RefusesAFastTurnWhoseShutterSkewWasCorrectedRoughly) {
    const Eigen::Isometry3d t2 = pose(5, {0, 0, 0});
    TwoViews v = make_two_views(cloud(600, 13), t2, 0.3, 14);
    // 90 deg/s over a 30 ms readout skews the rows 2.7 deg; a rate 40 % off leaves a shear of 1.1
    // deg, 10 px from the middle row to the top or bottom: a median miss of 3-4 px, as the
    // realistic preset's turn on the spot shows (slam/tracker_start.cpp).
    const double skew_deg = 2.7, left_px = 0.4 * skew_deg * M_PI / 180 * 525;
    for (std::size_t i = 0; i < v.f2.size(); ++i)
        v.f2.undistorted[i].x() += left_px * (v.f2.undistorted[i].y() - 239.5) / 240.0;
    std::string reason;
    solve::TwoViewOptions global_shutter;
    global_shutter.readout_skew_deg = 0;
    solve::initialize_two_view(kCamera, v.f1, v.f2, v.matches, global_shutter, &reason);
    EXPECT_EQ(reason.find("only turned"), std::string::npos) << reason;
    solve::TwoViewOptions rolling;
    rolling.readout_skew_deg = skew_deg;
    EXPECT_FALSE(solve::initialize_two_view(kCamera, v.f1, v.f2, v.matches, rolling, &reason).has_value());
    EXPECT_NE(reason.find("only turned"), std::string::npos) << reason;
}

TEST(PoseOptimizer, ConvergesFromAPerturbedPoseAndFlagsOutliers) {
    const Eigen::Isometry3d truth = pose(10, {0.5, -0.1, 1.0});
    const auto pts = cloud(400, 9);
    std::mt19937 rng(10);
    std::normal_distribution<double> n(0, 0.7);
    std::uniform_real_distribution<double> u(0, 640);
    std::vector<optimize::PoseObservation> obs;
    std::vector<bool> is_outlier;
    for (std::size_t i = 0; i < pts.size(); ++i) {
        const Eigen::Vector3d w = truth.inverse() * pts[i];  // points in front of the true camera
        const bool outlier = i % 5 == 0;                     // 20 % wrong matches
        const Eigen::Vector2d px = outlier ? Eigen::Vector2d(u(rng), u(rng) * 0.75)
                                           : project(truth, w) + Eigen::Vector2d(n(rng), n(rng));
        obs.push_back({px, w, 1.0, false});
        is_outlier.push_back(outlier);
    }
    Eigen::Isometry3d estimate = truth;
    estimate.linear() =
        estimate.linear() * Eigen::AngleAxisd(0.03, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
    estimate.translation() += Eigen::Vector3d(0.05, -0.04, 0.08);
    const int inliers = optimize::optimize_pose(kCamera, obs, estimate);
    EXPECT_LT((estimate.inverse().translation() - truth.inverse().translation()).norm(), 0.01);
    EXPECT_LT(rotation_error_deg(estimate.linear(), truth.linear()), 0.1);
    int caught = 0, wrongly = 0;
    for (std::size_t i = 0; i < obs.size(); ++i) {
        if (obs[i].outlier && is_outlier[i])
            ++caught;
        if (obs[i].outlier && !is_outlier[i])
            ++wrongly;
    }
    EXPECT_GE(caught, 75);  // of 80
    EXPECT_LE(wrongly, 8);  // of 320
    EXPECT_EQ(inliers, static_cast<int>(obs.size()) - caught - wrongly);
    const Eigen::Matrix3d r = estimate.linear();
    EXPECT_LT((r.transpose() * r - Eigen::Matrix3d::Identity()).norm(), 1e-12);
    EXPECT_NEAR(r.determinant(), 1.0, 1e-12);
}

TEST(PoseOptimizer, ConvergesFromAFarStartWithoutOutliers) {
    const Eigen::Isometry3d truth = pose(-20, {-0.3, 0.05, 2.0});
    std::vector<optimize::PoseObservation> obs;
    for (const auto& p : cloud(200, 21)) {
        const Eigen::Vector3d w = truth.inverse() * p;
        obs.push_back({project(truth, w), w, 1.0, false});
    }
    Eigen::Isometry3d estimate = truth;
    estimate.linear() = estimate.linear() *
                        Eigen::AngleAxisd(0.15, Eigen::Vector3d(0, 1, 0.2).normalized()).toRotationMatrix();
    estimate.translation() += Eigen::Vector3d(0.2, 0.1, -0.2);
    EXPECT_EQ(optimize::optimize_pose(kCamera, obs, estimate), 200);
    EXPECT_LT((estimate.inverse().translation() - truth.inverse().translation()).norm(), 1e-6);
    EXPECT_LT(rotation_error_deg(estimate.linear(), truth.linear()), 1e-5);
}

// Five cameras along a short walk over a cloud, the last three and every point perturbed from the
// truth; the first two fixed (they hold the gauge and the scale). Observations with 0.3 px noise.
struct PerturbedBundle {
    std::vector<Eigen::Vector3d> truth_points;
    std::vector<Eigen::Isometry3d> truth_poses;
    optimize::BaProblem problem;
};
PerturbedBundle perturbed_bundle() {
    PerturbedBundle b;
    b.truth_points = cloud(300, 12);
    const auto& truth_points = b.truth_points;
    auto& truth_poses = b.truth_poses;
    for (int k = 0; k < 5; ++k)
        truth_poses.push_back(pose(2.0 * k, {0.25 * k, 0.01 * k, 0.2 * k}));
    optimize::BaProblem& problem = b.problem;
    std::mt19937 rng(13);
    std::normal_distribution<double> n(0, 1);
    for (std::size_t k = 0; k < truth_poses.size(); ++k) {
        Eigen::Isometry3d start = truth_poses[k];
        if (k >= 2) {  // the first two hold the gauge (and scale)
            start.translation() += 0.03 * Eigen::Vector3d(n(rng), n(rng), n(rng));
            start.linear() =
                start.linear() * Eigen::AngleAxisd(0.01, Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized())
                                     .toRotationMatrix();
        }
        problem.cameras.push_back({start, k < 2});
    }
    for (std::size_t i = 0; i < truth_points.size(); ++i) {
        problem.points.push_back(truth_points[i] + 0.05 * Eigen::Vector3d(n(rng), n(rng), n(rng)));
        for (std::size_t k = 0; k < truth_poses.size(); ++k) {
            const Eigen::Vector2d px =
                project(truth_poses[k], truth_points[i]) + 0.3 * Eigen::Vector2d(n(rng), n(rng));
            if (kCamera.in_image(px))
                problem.observations.push_back({k, i, px, 1.0, false});
        }
    }
    return b;
}

double camera_error(const PerturbedBundle& b, std::size_t k) {
    return (b.problem.cameras[k].world_to_camera.inverse().translation() -
            b.truth_poses[k].inverse().translation())
        .norm();
}

TEST(BundleAdjuster, RecoversPosesAndPointsFromPerturbedStarts) {
    PerturbedBundle b = perturbed_bundle();
    const auto& truth_points = b.truth_points;
    const auto& truth_poses = b.truth_poses;
    optimize::BaProblem& problem = b.problem;
    ASSERT_TRUE(optimize::bundle_adjust(kCamera, problem, {.iterations = 30, .robust = true}));
    for (std::size_t k = 2; k < truth_poses.size(); ++k) {
        EXPECT_LT((problem.cameras[k].world_to_camera.inverse().translation() -
                   truth_poses[k].inverse().translation())
                      .norm(),
                  0.005)
            << k;
        EXPECT_LT(rotation_error_deg(problem.cameras[k].world_to_camera.linear(), truth_poses[k].linear()),
                  0.05)
            << k;
        // Still a rotation.
        const Eigen::Matrix3d r = problem.cameras[k].world_to_camera.linear();
        EXPECT_LT((r.transpose() * r - Eigen::Matrix3d::Identity()).norm(), 1e-9);
    }
    // Points: far better than their start (5 cm per axis), at the noise floor of far points.
    std::vector<double> err, start_err;
    for (std::size_t i = 0; i < truth_points.size(); ++i)
        err.push_back((problem.points[i] - truth_points[i]).norm());
    std::sort(err.begin(), err.end());
    EXPECT_LT(err[err.size() / 2], 0.03);
    EXPECT_LT(err[err.size() / 2], 0.4 * 0.05 * std::sqrt(3.0));
}

// A stop asked before the solve starts (a keyframe already waiting, as local mapping sees in a
// threaded recording) is honoured only after `min_iterations`: with none the start comes back
// untouched, yet the outlier test has run on it; with two the cameras are already near the truth.
TEST(BundleAdjuster, AStopAskedAtTheStartWaitsForTheMinimumIterations) {
    const std::atomic<bool> stop{true};
    PerturbedBundle none = perturbed_bundle(), two = perturbed_bundle();
    const PerturbedBundle start = perturbed_bundle();
    ASSERT_TRUE(optimize::bundle_adjust(kCamera, none.problem, {.iterations = 30, .stop = &stop}));
    ASSERT_TRUE(optimize::bundle_adjust(kCamera, two.problem,
                                        {.iterations = 30, .stop = &stop, .min_iterations = 2}));
    for (std::size_t k = 2; k < start.truth_poses.size(); ++k) {
        EXPECT_TRUE(
            none.problem.cameras[k].world_to_camera.isApprox(start.problem.cameras[k].world_to_camera))
            << k;
        EXPECT_GT(camera_error(start, k), 0.02) << k;
        EXPECT_LT(camera_error(two, k), 0.25 * camera_error(start, k)) << k;
    }
    // The outliers flagged on the untouched start outnumber those flagged after two iterations.
    auto outliers = [](const optimize::BaProblem& p) {
        return std::count_if(p.observations.begin(), p.observations.end(),
                             [](const optimize::BaObservation& o) { return o.outlier; });
    };
    EXPECT_GT(outliers(none.problem), 2 * outliers(two.problem));
}

}  // namespace
}  // namespace blindnav
