// The floor fit on maps with exact geometry: a corridor whose walls hold far more points than its
// floor (as in the SLAM maps of the sim routes), seen through an arbitrary similarity (a monocular
// map's frame), with and without a scale drift along the route.

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "core/common/error.hpp"
#include "core/common/sim3.hpp"
#include "core/feature/features.hpp"
#include "core/geometry/ground_plane.hpp"
#include "core/geometry/polyline.hpp"
#include "core/guidance/floor_fit.hpp"
#include "core/guidance/map_scale.hpp"
#include "core/session/route_session.hpp"
#include "core/session/verification.hpp"
#include "tests/support/corridor_map.hpp"

namespace blindnav {
namespace {

using test::Corridor;
using test::CorridorSpec;
using test::kEyeHeight;

double degrees_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) * 180 / M_PI;
}

const std::vector<Eigen::Vector2d> kLPath{{0, 0}, {0, 6}, {-5, 6}};
const std::vector<Eigen::Vector2d> kStraightPath{{0, 0}, {0, 11}};
const std::vector<Eigen::Vector2d> kSquarePath{{0, 0}, {0, 4}, {-4, 4}, {-4, 0}, {0, 0}};

TEST(FloorFit, FindsASparseFloorUnderRicherWalls) {
    // 2 % of the points on the floor: hypotheses drawn from every point would almost never be floor.
    // The cameras look 8 degrees down, so their own "up" leans forward: on the straight path, only
    // the path says which way is level.
    for (const auto& path : {kLPath, kStraightPath}) {
        const Corridor corridor({.path = path, .floor_points = 160, .wall_points = 8000});
        std::string why;
        const auto floor = guidance::fit_floor(corridor.map(), &why);
        ASSERT_TRUE(floor.has_value()) << why;
        EXPECT_LT(degrees_between(floor->plane.normal, Corridor::true_up()), 1.0);
        EXPECT_NEAR(floor->camera_height_units * Corridor::true_scale(), kEyeHeight, 0.01 * kEyeHeight);
        EXPECT_GE(floor->local_heights, floor->keyframes / 2);
        EXPECT_LT(floor->height_spread, 0.01);  // no drift: the same height everywhere
    }
}

TEST(FloorFit, AScaleDriftShowsInTheSpreadOfTheLocalHeights) {
    // The second half of the map is 6 % smaller: the local heights are 1.6 m and 1.504 m in the
    // first half's metres, the median one of them, and the spread about 3 %.
    const Corridor corridor(
        {.path = kLPath, .floor_points = 800, .wall_points = 8000, .second_half_scale = 0.94});
    const auto floor = guidance::fit_floor(corridor.map());
    ASSERT_TRUE(floor.has_value());
    const double height_m = floor->camera_height_units * Corridor::true_scale();
    EXPECT_GE(height_m, 0.94 * kEyeHeight - 0.01);
    EXPECT_LE(height_m, kEyeHeight + 0.01);
    EXPECT_NEAR(floor->height_spread, 0.03, 0.01);
}

TEST(FloorFit, TheFloorAtTheEndOfAnUnclosedLoopDoesNotCountUnderItsStart) {
    // The walk ends where it began, and the map's last quarter has sunk 15 cm: under the first
    // keyframes lies the floor mapped at the end as well, 15 cm too low for them.
    const Corridor corridor(
        {.path = kSquarePath, .floor_points = 1200, .wall_points = 8000, .last_quarter_drop = 0.15});
    const auto floor = guidance::fit_floor(corridor.map());
    ASSERT_TRUE(floor.has_value());
    EXPECT_NEAR(floor->camera_height_units * Corridor::true_scale(), kEyeHeight, 0.01 * kEyeHeight);
    EXPECT_LT(floor->height_spread, 0.01);
    ASSERT_EQ(floor->keyframe_heights.size(), static_cast<std::size_t>(floor->keyframes));
    for (std::size_t k = 0; k < floor->keyframe_heights.size(); ++k) {
        if (floor->keyframe_heights[k] > 0) {
            EXPECT_NEAR(floor->keyframe_heights[k] * Corridor::true_scale(), kEyeHeight, 0.03)
                << "keyframe " << k;
        }
    }
}

TEST(FloorFit, TheFloorAKeyframeSeesAheadMeasuresItsHeightToo) {
    const Corridor corridor(
        {.path = kLPath, .floor_points = 800, .wall_points = 6000, .keyframes_see_ahead = true});
    const auto floor = guidance::fit_floor(corridor.map());
    ASSERT_TRUE(floor.has_value());
    EXPECT_GE(floor->ahead_heights, floor->keyframes / 2);
    EXPECT_NEAR(floor->camera_height_units * Corridor::true_scale(), kEyeHeight, 0.01 * kEyeHeight);
}

TEST(FloorFit, NoFloorPointsNoFloor) {
    const Corridor corridor({.path = kLPath, .floor_points = 0, .wall_points = 30});
    std::string why;
    EXPECT_FALSE(guidance::fit_floor(corridor.map(), &why).has_value());
    EXPECT_FALSE(why.empty());
}

// What verify makes of the floor: nothing to say of a level map, the drift of a drifting one, and
// no floor at all; either fault makes the verdict "not good enough", whatever the walk.
TEST(MapGeometryProblems, VerifySaysWhenTheScaleDriftsOrTheFloorIsMissing) {
    const Corridor level({.path = kLPath, .floor_points = 800, .wall_points = 8000});
    std::optional<session::RoutePlan> plan;
    EXPECT_TRUE(session::geometry_problems(level.map(), kEyeHeight, std::nullopt, &plan).empty());
    ASSERT_TRUE(plan.has_value());
    ASSERT_EQ(plan->legs.size(), 1u);
    EXPECT_NEAR(plan->legs[0].geometry.frame.metres_per_unit() / Corridor::true_scale(), 1.0, 0.01);

    const Corridor drifting(
        {.path = kLPath, .floor_points = 800, .wall_points = 8000, .second_half_scale = 0.88});
    const auto drift = session::geometry_problems(drifting.map(), kEyeHeight, std::nullopt);
    ASSERT_EQ(drift.size(), 1u);
    // Heights of 1.6 and 1.408 m: half their difference is 6.0 % of the higher, 6.8 % of the lower.
    EXPECT_TRUE(drift[0].find("scale drifts by about 6 %") != std::string::npos ||
                drift[0].find("scale drifts by about 7 %") != std::string::npos)
        << drift[0];

    const Corridor bare({.path = kLPath, .floor_points = 0, .wall_points = 30});
    const auto none = session::geometry_problems(bare.map(), kEyeHeight, std::nullopt);
    ASSERT_EQ(none.size(), 1u);
    EXPECT_NE(none[0].find("cannot find the floor"), std::string::npos) << none[0];

    session::VerificationTally tally(drifting.map());
    tally.add_map_problem(drift[0]);
    const session::Verdict verdict = tally.verdict();
    EXPECT_FALSE(verdict.usable);
    EXPECT_NE(std::find(verdict.problems.begin(), verdict.problems.end(), drift[0]), verdict.problems.end());
}

// A route whose recording lost track for good between 7 and 12 m along a 23 m corridor and went on
// in a segment of its own that never met the first: the route is guided in two legs, each levelled
// and scaled by the eye height over its own floor, and the gap is said where it is.
const std::vector<Eigen::Vector2d> kLongPath{{0, 0}, {0, 14}, {-9, 14}};
constexpr double kGapFrom = 7, kGapTo = 12;

TEST(RoutePlan, APartMappedApartIsALegOfItsOwnWithTheGapBetween) {
    const Corridor gapped({.path = kLongPath,
                           .floor_points = 1200,
                           .wall_points = 9000,
                           .gap_from = kGapFrom,
                           .gap_to = kGapTo});
    const session::RoutePlan plan = session::route_plan(gapped.map(), kEyeHeight, false, "gapped");
    ASSERT_EQ(plan.legs.size(), 2u);
    EXPECT_EQ(plan.gaps(), 1u);
    EXPECT_EQ(session::route_gaps(gapped.map()), 1u);
    EXPECT_EQ(plan.legs[0].segment, 0);
    EXPECT_EQ(plan.legs[1].segment, 1);
    // Each part in metres, whatever its map's scale (the keyframes end 0.25 m short of the gap).
    EXPECT_NEAR(plan.legs[0].geometry.frame.metres_per_unit() / Corridor::true_scale(), 1.0, 0.02);
    EXPECT_NEAR(plan.legs[1].geometry.frame.metres_per_unit() / Corridor::second_segment_scale(), 1.0, 0.02);
    EXPECT_NEAR(plan.legs[0].geometry.route.length(), kGapFrom - 0.25, 0.3);
    EXPECT_NEAR(plan.legs[1].geometry.route.length(), 23 - kGapTo, 0.6);  // the corner is smoothed
    EXPECT_DOUBLE_EQ(plan.legs[1].start_m, plan.legs[0].geometry.route.length());
    EXPECT_NEAR(plan.legs[1].gap_before_s, (kGapTo - kGapFrom + 0.25) * Corridor::seconds_per_metre(), 0.01);
    // The second leg's turn is where the corridor turns, 2 m into it, and turns as the corridor
    // recorded in one piece does (the second segment's frame is mirrored by nothing).
    const Corridor whole({.path = kLongPath, .floor_points = 1200, .wall_points = 9000});
    const guidance::Route one = session::route_geometry(whole.map(), kEyeHeight, false, "whole").route;
    ASSERT_EQ(one.turn_points().size(), 1u);
    ASSERT_EQ(plan.legs[1].geometry.route.turn_points().size(), 1u);
    EXPECT_NEAR(plan.legs[1].geometry.route.turn_points()[0].s, 14 - kGapTo, 0.5);
    // (Within 10 degrees: the leg comes to the corner along 2 m only, a fifth of the whole.)
    EXPECT_NEAR(plan.legs[1].geometry.route.turn_points()[0].angle_deg, one.turn_points()[0].angle_deg, 10);
    EXPECT_GT(std::abs(one.turn_points()[0].angle_deg), 60);
    EXPECT_TRUE(plan.legs[0].geometry.route.turn_points().empty());

    const auto sentences = session::gap_sentences(plan);
    ASSERT_EQ(sentences.size(), 1u);
    EXPECT_EQ(sentences[0], "The route has a gap after 7 metres: walk that part again.");
    EXPECT_EQ(session::gap_sentences(plan, "guidance pauses there")[0],
              "The route has a gap after 7 metres: guidance pauses there.");
    // Verify names it among the map's problems; the one-part route_geometry refuses the map.
    const auto problems = session::geometry_problems(gapped.map(), kEyeHeight, std::nullopt);
    ASSERT_EQ(problems.size(), 1u) << problems[0];
    EXPECT_EQ(problems[0], "the route has a gap after 7 metres: walk that part again");
    EXPECT_THROW(session::route_geometry(gapped.map(), kEyeHeight, false, "gapped"), Error);

    // Walked the other way: the second part first, the gap after its 11 metres.
    const session::RoutePlan back = session::route_plan(gapped.map(), kEyeHeight, true, "gapped");
    ASSERT_EQ(back.legs.size(), 2u);
    EXPECT_EQ(back.legs[0].segment, 1);
    EXPECT_DOUBLE_EQ(back.legs[0].geometry.route.length(), plan.legs[1].geometry.route.length());
    EXPECT_DOUBLE_EQ(back.legs[1].gap_before_s, plan.legs[1].gap_before_s);
    EXPECT_NEAR((back.legs[0].geometry.route.start() - plan.legs[1].geometry.route.end()).norm(), 0, 1e-9);
    EXPECT_EQ(session::gap_sentences(back)[0],
              "The route has a gap after " +
                  std::to_string(std::lround(plan.legs[1].geometry.route.length())) +
                  " metres: walk that part again.");
}

// A scale measured between two places is in one segment's units: check points across the gap are
// refused, and a stored scale does not scale the parts of a route with gaps (the eye height does).
TEST(RoutePlan, AStoredScaleIsForARouteWithoutGaps) {
    const Corridor gapped({.path = kLongPath,
                           .floor_points = 1200,
                           .wall_points = 9000,
                           .gap_from = kGapFrom,
                           .gap_to = kGapTo});
    const double per_metre = Corridor::seconds_per_metre();
    EXPECT_THROW(guidance::scale_from_check_points(gapped.map(), 2 * per_metre, 16 * per_metre, 14.0), Error);
    const guidance::StoredScale within =  // 6 m apart on the corridor's second leg
        guidance::scale_from_check_points(gapped.map(), 16 * per_metre, 22 * per_metre, 6.0);
    EXPECT_NEAR(within.metres_per_unit / Corridor::second_segment_scale(), 1.0, 0.05);
    const session::RoutePlan plan =
        session::route_plan(gapped.map(), kEyeHeight, false, "gapped", guidance::explicit_scale(5.0));
    ASSERT_EQ(plan.legs.size(), 2u);
    EXPECT_NEAR(plan.legs[0].geometry.frame.metres_per_unit() / Corridor::true_scale(), 1.0, 0.02);
    EXPECT_NEAR(plan.legs[1].geometry.frame.metres_per_unit() / Corridor::second_segment_scale(), 1.0, 0.02);
}

// The floor of one segment is fitted to its own keyframes and points: the whole map, two frames
// mixed, has no single floor at the eye height.
TEST(RoutePlan, EachSegmentHasItsOwnFloor) {
    const Corridor gapped({.path = kLongPath,
                           .floor_points = 1200,
                           .wall_points = 9000,
                           .gap_from = kGapFrom,
                           .gap_to = kGapTo});
    for (int segment : {0, 1}) {
        guidance::FloorFitOptions options;
        options.segment = segment;
        const auto fit = guidance::fit_floor(gapped.map(), nullptr, options);
        ASSERT_TRUE(fit.has_value()) << segment;
        const double scale = segment == 0 ? Corridor::true_scale() : Corridor::second_segment_scale();
        EXPECT_NEAR(fit->camera_height_units * scale, kEyeHeight, 0.03) << segment;
        EXPECT_EQ(fit->keyframes, static_cast<int>(gapped.map().keyframes_in_order(segment).size()));
    }
}

}  // namespace
}  // namespace blindnav
