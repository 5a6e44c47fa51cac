// Guidance on ground-truth poses of the synthetic routes: the route built from the record pass's
// camera centres, the navigate pass's exact poses fed in, the results checked against the
// simulator's labels (computed from its own geometry) and against the bars.
#include <cmath>

#include <gtest/gtest.h>

#include "core/geometry/ground_plane.hpp"
#include "core/guidance/cue_policy.hpp"
#include "core/guidance/guide.hpp"
#include "core/guidance/obstacle_distance.hpp"
#include "core/sim/route.hpp"
#include "core/sim/simulation.hpp"
#include "tests/support/guidance_score.hpp"

namespace blindnav {
namespace {

struct RouteCase {
    const char* route;
};
class GuidanceOnTruth : public ::testing::TestWithParam<RouteCase> {};
INSTANTIATE_TEST_SUITE_P(Routes, GuidanceOnTruth,
                         ::testing::Values(RouteCase{"straight"}, RouteCase{"L"}, RouteCase{"U"},
                                           RouteCase{"square"}, RouteCase{"zigzag"}),
                         [](const auto& info) { return std::string(info.param.route); });

TEST_P(GuidanceOnTruth, NextStepOffRouteAndLateralDistanceMeetTheBars) {
    sim::SceneSpec spec;
    spec.name = GetParam().route;
    spec.route = sim::named_route(GetParam().route);
    spec.seed = 3;
    const sim::Simulation sim(spec, {}, sim::PhotoLibrary{});
    // The route: record-pass camera centres about every 6th frame, as keyframes would be.
    std::vector<Eigen::Vector2d> centres;
    const auto& rec = sim.samples(sim::Pass::record);
    for (std::size_t i = 0; i < rec.size(); i += 6)
        centres.push_back(geometry::to_ground(rec[i].camera_to_world.translation()));
    centres.push_back(geometry::to_ground(rec.back().camera_to_world.translation()));
    guidance::Guide guide(guidance::Route(centres), guidance::GroundFrame::world_y_up());
    guidance::CuePolicy cues;

    test::GuidanceScore score(sim.recorded_path().length());
    double hint = 0;
    const auto& nav = sim.samples(sim::Pass::navigate);
    for (std::size_t i = 0; i < nav.size(); ++i) {
        const sim::FrameLabel label = sim.label(nav[i].camera_to_world, hint, nullptr);
        hint = label.route_s;
        const guidance::Guidance g = guide.update(nav[i].camera_to_world, guidance::PoseQuality::trusted);
        ASSERT_TRUE(g.valid);
        const auto cue = cues.update(nav[i].t, guidance::PoseQuality::trusted, g, std::nullopt);
        score.add(nav[i].t, label, nav[i].camera_to_world.translation(), g, cue);
    }
    const test::GuidanceResult r = score.result();
    std::cerr << GetParam().route << ": " << r.summary() << "\n";
    EXPECT_GE(r.step_rate(), 0.98);
    EXPECT_LE(r.lateral_error_median_m, 0.10);
    EXPECT_GT(r.excursions, 0);
    EXPECT_EQ(r.announced_in_time, r.excursions);
    EXPECT_LE(r.false_alerts, static_cast<int>(std::floor(r.walked_m / 100.0)));
}

TEST(Guide, WithoutATrustedPoseItSaysNothingAboutTheRoute) {
    guidance::Guide guide(guidance::Route({{0, 0}, {0, 5}, {0, 10}}), guidance::GroundFrame::world_y_up());
    const auto g = guide.update(Eigen::Isometry3d::Identity(), guidance::PoseQuality::low_confidence);
    EXPECT_FALSE(g.valid);
    EXPECT_EQ(g.next_step, guidance::NextStep::unknown);
}

TEST(Guide, SidesFollowTheGroundConvention) {
    // Route along +z from the origin. A camera at x = -1 (its right, facing +z) is right of the route.
    guidance::Guide guide(guidance::Route({{0, 0}, {0, 5}, {0, 10}}), guidance::GroundFrame::world_y_up());
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = geometry::look_rotation(Eigen::Vector3d(0, 0, 1));
    pose.translation() = Eigen::Vector3d(-1.0, 1.6, 2.0);
    const auto g = guide.update(pose, guidance::PoseQuality::trusted);
    EXPECT_NEAR(g.lateral_m, 1.0, 1e-9);
    EXPECT_GT(g.signed_lateral_m, 0);
    EXPECT_TRUE(g.off_route);
    EXPECT_LT(g.heading_error_deg, 0);  // the route is to the left
    EXPECT_NEAR(g.route_s, 2.0, 1e-9);
    EXPECT_NEAR(g.route_left, 8.0, 1e-9);
    guidance::CuePolicy cues;
    const auto cue = cues.update(0.0, guidance::PoseQuality::trusted, g, std::nullopt);
    ASSERT_TRUE(cue.has_value());
    EXPECT_EQ(cue->kind, guidance::CueKind::off_route);
    EXPECT_EQ(cue->text, "Off route, go left");
}

TEST(CuePolicy, TheMostUrgentWinsAndNothingPilesUp) {
    guidance::Guide guide(guidance::Route({{0, 0}, {0, 5}, {0, 10}}), guidance::GroundFrame::world_y_up());
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = geometry::look_rotation(Eigen::Vector3d(0, 0, 1));
    pose.translation() = Eigen::Vector3d(-1.0, 1.6, 2.0);
    const auto g = guide.update(pose, guidance::PoseQuality::trusted);
    guidance::CuePolicy cues;
    // Off route and an obstacle at once: the obstacle is said, the off-route cue is not queued.
    const auto first =
        cues.update(0.0, guidance::PoseQuality::trusted, g, guidance::ObstacleWarning{"person", 1.2});
    ASSERT_TRUE(first.has_value());
    EXPECT_EQ(first->kind, guidance::CueKind::obstacle);
    // While the obstacle warning plays, the less urgent off-route cue does not cut it off.
    EXPECT_FALSE(cues.update(0.1, guidance::PoseQuality::trusted, g, std::nullopt).has_value());
    // Once it has finished, off-route is said.
    const auto later = cues.update(2.0, guidance::PoseQuality::trusted, g, std::nullopt);
    ASSERT_TRUE(later.has_value());
    EXPECT_EQ(later->kind, guidance::CueKind::off_route);
    // Not repeated faster than the interval, and repeat-last gives it back.
    EXPECT_FALSE(cues.update(3.0, guidance::PoseQuality::trusted, g, std::nullopt).has_value());
    EXPECT_EQ(cues.repeat_last()->kind, guidance::CueKind::off_route);
    // Losing the position is said at once, even over a recent cue of lower urgency.
    const auto lost = cues.update(3.1, guidance::PoseQuality::lost, guidance::Guidance{}, std::nullopt);
    ASSERT_TRUE(lost.has_value());
    EXPECT_EQ(lost->kind, guidance::CueKind::lost);
    EXPECT_EQ(lost->text, "Position lost. Stop and wait.");
    const auto found = cues.update(6.0, guidance::PoseQuality::trusted, g, std::nullopt);
    ASSERT_TRUE(found.has_value());
    EXPECT_EQ(found->kind, guidance::CueKind::relocalized);
}

}  // namespace
}  // namespace blindnav

namespace blindnav {
namespace {

// Obstacle distance from where the box meets the floor, on ground-truth poses and the renderer's own
// boxes of the boards: within 15 % of the true distance at 1-4 m (the bar), and boards placed
// on the route are reported on the path while ahead.
TEST(ObstacleDistance, FromTheBoxFootOnTheFloor) {
    for (const char* route : {"straight", "L", "zigzag"}) {
        sim::SceneSpec spec;
        spec.name = route;
        spec.route = sim::named_route(route);
        spec.seed = 3;
        sim::Simulation sim(spec, {}, sim::PhotoLibrary{});
        std::vector<Eigen::Vector2d> centres;
        for (const auto& s : sim.samples(sim::Pass::record))
            centres.push_back(geometry::to_ground(s.camera_to_world.translation()));
        const guidance::Route r(centres);
        const auto frame = guidance::GroundFrame::world_y_up();
        const camera::PinholeCamera cam = sim.camera().pinhole();
        int checked = 0, within = 0, on_route_ahead = 0, said_on_path = 0;
        double worst = 0;
        for (std::size_t i = 0; i < sim.frame_count(sim::Pass::navigate); i += 3) {
            const sim::RenderedFrame f = sim.frame(sim::Pass::navigate, i);
            for (const auto& o : f.label.obstacles) {
                const cv::Rect& b = o.box;
                const bool whole = b.x > 1 && b.y > 1 && b.x + b.width < cam.width() - 1 &&
                                   b.y + b.height < cam.height() - 3;
                if (!whole || o.distance_m < 1.0 || o.distance_m > 4.0 || o.visible_pixels < 1500)
                    continue;
                const auto e = guidance::estimate_obstacle(
                    frame, cam, f.camera_to_world,
                    {double(b.x), double(b.y), double(b.width), double(b.height)}, r, f.label.route_s);
                ASSERT_TRUE(e.has_value());
                ++checked;
                const double rel = std::abs(e->distance_m - o.distance_m) / o.distance_m;
                worst = std::max(worst, rel);
                within += rel <= 0.15;
                const auto& board = sim.obstacles()[static_cast<std::size_t>(o.obstacle)];
                if (board.on_route && f.label.lateral_m < 0.3) {
                    ++on_route_ahead;
                    said_on_path += e->on_path;
                }
            }
        }
        std::cerr << route << ": " << within << "/" << checked << " obstacle distances within 15 % (worst "
                  << 100 * worst << " %), " << said_on_path << "/" << on_route_ahead
                  << " on-route boards said on the path\n";
        ASSERT_GT(checked, 0) << route;
        EXPECT_EQ(within, checked) << route;
        EXPECT_EQ(said_on_path, on_route_ahead) << route;
    }
}

}  // namespace
}  // namespace blindnav
