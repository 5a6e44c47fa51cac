// Adjustments weigh an aligned keyframe observation by SlamContext::aligned_sigma and a detected
// one by its level alone; Keyframe keeps which features were aligned through feature pruning.
// Observations of a point from alike directions share one observation's weight in the cost
// (SlamContext::shared_view_deg) but are each still tested as outliers on their own sigma.
#include <cmath>
#include <map>
#include <set>

#include <gtest/gtest.h>

#include "core/optimize/bundle_adjuster.hpp"
#include "core/slam/map_maintenance.hpp"
#include "tests/support/map_fixture.hpp"
#include "tests/support/slam_context_fixture.hpp"

namespace blindnav::slam {
namespace {

// Aligns (in place: the same pixel) every third linked feature of `kf`; returns their points.
std::set<data::PointId> refine_every_third(data::Keyframe& kf) {
    std::vector<std::pair<std::size_t, Eigen::Vector2d>> moves;
    std::set<data::PointId> points;
    for (std::size_t i = 0; i < kf.points().size(); ++i) {
        if (kf.point(i) != data::kNone && i % 3 == 0) {
            moves.emplace_back(i, kf.features().undistorted[i]);
            points.insert(kf.point(i));
        }
    }
    kf.refine_positions(moves);
    return points;
}

TEST(BundleWeights, AlignedObservationsWeighByTheirSigmaAndDetectedOnesByTheirLevel) {
    data::Map map;
    test::build_fixture_map(map);
    const std::vector<data::KeyframeId> order = map.keyframes_in_order();
    data::Keyframe& kf = *map.keyframe(order[2]);
    const std::set<data::PointId> refined_points = refine_every_third(kf);
    ASSERT_GT(refined_points.size(), 10u);

    for (double sigma : {1.0, 0.25}) {
        SlamContext ctx = test::fixture_slam_context();
        ctx.aligned_sigma = sigma;
        const std::set<data::KeyframeId> active(order.begin(), order.end());
        const PreparedBundle bundle = prepare_bundle(ctx, map, active, order.front());
        int aligned = 0, detected = 0;
        for (const optimize::BaObservation& o : bundle.problem.observations) {
            const data::KeyframeId kf_id = bundle.cameras[o.camera];
            const data::PointId p = bundle.points[o.point];
            const auto feature = static_cast<std::size_t>(map.point(p)->observations().at(kf_id));
            const data::Keyframe& k = *map.keyframe(kf_id);
            const double level_info =
                1.0 / ctx.level_sigma2[static_cast<std::size_t>(k.features().keypoints[feature].octave)];
            const bool is_aligned = kf_id == kf.id() && refined_points.count(p) != 0;
            EXPECT_EQ(k.refined(feature), is_aligned);
            EXPECT_NEAR(o.information, is_aligned ? level_info / (sigma * sigma) : level_info,
                        1e-12 * level_info);
            (is_aligned ? aligned : detected)++;
        }
        EXPECT_EQ(aligned, static_cast<int>(refined_points.size()));
        EXPECT_GT(detected, aligned);
    }
}

TEST(BundleWeights, PruningFeaturesKeepsWhichWereAligned) {
    data::Map map;
    test::build_fixture_map(map);
    data::Keyframe& kf = *map.keyframe(map.keyframes_in_order()[3]);
    std::set<data::PointId> refined_points = refine_every_third(kf);
    // Unlink every fourth linked feature, so that pruning moves the others to new indices.
    std::vector<data::PointId> unlinked;
    for (std::size_t i = 0; i < kf.points().size(); ++i) {
        if (kf.point(i) != data::kNone && i % 4 == 1)
            unlinked.push_back(kf.point(i));
    }
    for (data::PointId p : unlinked) {
        map.erase_observation(kf.id(), p);
        refined_points.erase(p);
    }
    const std::size_t before = kf.features().size();
    map.drop_unmatched_features();
    ASSERT_LT(kf.features().size(), before);
    ASSERT_GT(refined_points.size(), 10u);
    int refined = 0;
    for (std::size_t i = 0; i < kf.points().size(); ++i) {
        EXPECT_EQ(kf.refined(i), refined_points.count(kf.point(i)) != 0) << "feature " << i;
        refined += kf.refined(i);
    }
    EXPECT_EQ(refined, static_cast<int>(refined_points.size()));
}

// The count is made here from the geometry, not taken from prepare_bundle: for each observation,
// the keyframes (itself included) that see its point within the angle.
TEST(BundleWeights, ObservationsFromAlikeDirectionsShareOneWeight) {
    data::Map map;
    test::build_fixture_map(map, 8, 300);
    const std::vector<data::KeyframeId> order = map.keyframes_in_order();
    const std::set<data::KeyframeId> active(order.begin(), order.end());
    for (double degrees : {0.0, 3.0}) {
        SlamContext ctx = test::fixture_slam_context();
        ctx.shared_view_deg = degrees;
        const PreparedBundle bundle = prepare_bundle(ctx, map, active, order.front());
        int shared = 0, whole = 0;
        for (const optimize::BaObservation& o : bundle.problem.observations) {
            const data::KeyframeId kf_id = bundle.cameras[o.camera];
            const data::MapPoint& p = *map.point(bundle.points[o.point]);
            const Eigen::Vector3d mine = (p.position() - map.keyframe(kf_id)->centre()).normalized();
            int alike = 0;
            for (const auto& [other, feature] : p.observations()) {
                const Eigen::Vector3d theirs = (p.position() - map.keyframe(other)->centre()).normalized();
                const double angle = std::acos(std::min(1.0, mine.dot(theirs))) * 180 / M_PI;
                alike += other == kf_id || (degrees > 0 && angle < degrees) ? 1 : 0;
            }
            EXPECT_NEAR(o.share, 1.0 / alike, 1e-12);
            // The observation's own information is untouched: the outlier test uses it.
            const auto feature = static_cast<std::size_t>(p.observations().at(kf_id));
            const auto octave = map.keyframe(kf_id)->features().keypoints[feature].octave;
            EXPECT_NEAR(o.information, 1.0 / ctx.level_sigma2[static_cast<std::size_t>(octave)], 1e-12);
            (o.share < 1 ? shared : whole)++;
        }
        if (degrees == 0) {
            EXPECT_EQ(shared, 0);
        } else {
            // The fixture has both: points far down the walls (alike from every keyframe) and
            // near ones (seen from clearly different directions).
            EXPECT_GT(shared, 50);
            EXPECT_GT(whole, 50);
        }
    }
}

// One free point, two fixed cameras whose observations disagree by 4 px across the epipolar line
// (a disagreement along it would only move the depth): the solution lies
// between them in proportion to their weights, and an observation left beyond the chi-square
// gate is an outlier whatever its share.
TEST(BundleWeights, ShareScalesTheCostButNotTheOutlierTest) {
    const camera::PinholeCamera cam(500, 500, 320, 240, 640, 480);
    const Eigen::Vector3d point(0.2, -0.1, 5.0);
    Eigen::Isometry3d a = Eigen::Isometry3d::Identity(), b = Eigen::Isometry3d::Identity();
    b.translation() = Eigen::Vector3d(-1.0, 0, 0);  // world-to-camera: camera b sits at x = +1
    auto solve = [&](double share_b) {
        optimize::BaProblem problem;
        problem.cameras = {{a, true}, {b, true}};
        problem.points = {point + Eigen::Vector3d(0.05, 0.05, 0.2)};
        problem.observations.push_back({0, 0, cam.project(a * point), 1.0, false, 1.0});
        problem.observations.push_back(
            {1, 0, cam.project(b * point) + Eigen::Vector2d(0, 4), 1.0, false, share_b});
        EXPECT_TRUE(optimize::bundle_adjust(cam, problem, {.iterations = 50, .robust = false}));
        return problem;
    };
    const optimize::BaProblem even = solve(1.0), light = solve(0.01);
    auto error_in = [&](const optimize::BaProblem& p, std::size_t o) {
        const optimize::BaObservation& obs = p.observations[o];
        return (cam.project(p.cameras[obs.camera].world_to_camera * p.points[0]) - obs.pixel).norm();
    };
    // Equal weights: the 4 px split about evenly; camera b at 1 % of a's weight: b takes nearly all.
    EXPECT_NEAR(error_in(even, 0), error_in(even, 1), 0.2);
    EXPECT_LT(error_in(light, 0), 0.1);
    EXPECT_GT(error_in(light, 1), 3.8);
    // 3.8 px on a sigma of 1 px is beyond the gate (2.45 px) although its share is 1 %.
    EXPECT_TRUE(light.observations[1].outlier);
    EXPECT_FALSE(light.observations[0].outlier);
    EXPECT_FALSE(even.observations[0].outlier);
}

}  // namespace
}  // namespace blindnav::slam
