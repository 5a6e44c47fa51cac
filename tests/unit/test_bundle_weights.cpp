// Adjustments weigh an aligned keyframe observation by SlamContext::aligned_sigma and a detected
// one by its level alone; Keyframe keeps which features were aligned through feature pruning.
#include <cmath>
#include <map>
#include <set>

#include <gtest/gtest.h>

#include "core/slam/map_maintenance.hpp"
#include "tests/support/map_fixture.hpp"

namespace blindnav::slam {
namespace {

SlamContext fixture_context() {
    SlamContext c;
    c.camera = camera::PinholeCamera(525, 525, 319.5, 239.5, 640, 480);
    c.width = 640;
    c.height = 480;
    for (int l = 0; l < 8; ++l) {
        c.level_scales.push_back(std::pow(1.2, l));
        c.level_sigma2.push_back(std::pow(1.2, 2 * l));
    }
    return c;
}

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
        SlamContext ctx = fixture_context();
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

}  // namespace
}  // namespace blindnav::slam
