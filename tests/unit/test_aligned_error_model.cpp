// measure_aligned_errors recovers the size and the correlation along tracks of aligned
// observations' errors put there, ignores detected observations and leaves out what the
// adjustment's gate would reject.
#include <cmath>
#include <map>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "core/slam/aligned_error_model.hpp"
#include "tests/support/map_fixture.hpp"
#include "tests/support/slam_context_fixture.hpp"

namespace blindnav::slam {
namespace {

// Moves every observation of every point by an error sequence along the point's track (keyframe
// order): stationary AR(1) with per-axis sigma `sigma` (in level sigmas) and correlation `rho`.
// Only points with an odd id are moved (and so flagged aligned); the others keep their exact,
// detected observations, which would dilute the measure if it counted them.
void perturb_tracks(data::Map& map, double sigma, double rho, const SlamContext& ctx, unsigned seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> normal(0.0, 1.0);
    std::map<data::KeyframeId, std::vector<std::pair<std::size_t, Eigen::Vector2d>>> aligned;
    for (data::PointId pid : map.point_ids()) {
        if (pid % 2 == 0)
            continue;
        Eigen::Vector2d e(sigma * normal(rng), sigma * normal(rng));
        bool first = true;
        for (const auto& [kf_id, f] : map.point(pid)->observations()) {
            if (!first)
                e = rho * e + std::sqrt(1 - rho * rho) * sigma * Eigen::Vector2d(normal(rng), normal(rng));
            first = false;
            const data::Keyframe& kf = *map.keyframe(kf_id);
            const auto feature = static_cast<std::size_t>(f);
            const auto octave = static_cast<std::size_t>(kf.features().keypoints[feature].octave);
            aligned[kf_id].emplace_back(
                feature, kf.features().undistorted[feature] + e * std::sqrt(ctx.level_sigma2[octave]));
        }
    }
    for (auto& [id, moves] : aligned)
        map.keyframe(id)->refine_positions(moves);
}

TEST(AlignedErrorModel, MeasuresTheSizeAndCorrelationPutOnTheTracks) {
    const SlamContext ctx = test::fixture_slam_context();
    {
        data::Map exact;
        test::build_fixture_map(exact, 8, 600);
        const AlignedErrorStats none = measure_aligned_errors(ctx, exact);
        EXPECT_EQ(none.observations, 0);  // nothing aligned yet
    }
    for (double rho : {0.0, 0.6}) {
        data::Map map;
        test::build_fixture_map(map, 8, 600);
        perturb_tracks(map, 0.4, rho, ctx, 3);
        const AlignedErrorStats s = measure_aligned_errors(ctx, map);
        ASSERT_GT(s.observations, 1000);
        ASSERT_GT(s.pairs, 700);
        EXPECT_NEAR(s.rms, 0.4, 0.03) << "rho " << rho;
        EXPECT_NEAR(s.lag1_correlation, rho, 0.06);
    }
}

// An error beyond the adjustment's gate at the context's sigma is an outlier, not a measure of
// the others: it is left out.
TEST(AlignedErrorModel, LeavesOutWhatTheGateRejects) {
    SlamContext ctx = test::fixture_slam_context();
    data::Map map;
    test::build_fixture_map(map, 8, 600);
    perturb_tracks(map, 0.4, 0.0, ctx, 5);
    const AlignedErrorStats wide = measure_aligned_errors(ctx, map);
    // Gate at sqrt(5.991) * 0.1 = 0.245 level sigmas: for errors of 0.4 per axis, 17 % lie within.
    ctx.aligned_sigma = 0.1;
    const AlignedErrorStats narrow = measure_aligned_errors(ctx, map);
    EXPECT_GT(narrow.observations, wide.observations / 10);
    EXPECT_LT(narrow.observations, wide.observations / 4);
    EXPECT_LT(narrow.rms, 0.2);
}

}  // namespace
}  // namespace blindnav::slam
