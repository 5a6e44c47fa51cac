// Guidance on ground-truth poses of the synthetic routes: the route built from the record pass's
// camera centres, the navigate pass's exact poses fed in, the results checked against the
// simulator's labels (computed from its own geometry) and against the bars.
#include <cmath>
#include <map>
#include <numbers>
#include <random>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "core/geometry/ground_plane.hpp"
#include "core/guidance/cue_policy.hpp"
#include "core/guidance/guide.hpp"
#include "core/guidance/obstacle_depth.hpp"
#include "core/guidance/obstacle_distance.hpp"
#include "core/guidance/obstacle_tracks.hpp"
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
    struct Announced {
        Eigen::Vector2d where;
        std::string text;
    };
    std::vector<Announced> turns_ahead;
    std::map<double, int> announced_turn;  // by the turn's place along the route
    std::set<double> eligible_turn;
    double hint = 0;
    double speaking_until = -1;  // the last cue's speech, at the policy's rate
    const double speech_seconds_per_char = guidance::CuePolicyOptions{}.speech_seconds_per_char;
    const auto& nav = sim.samples(sim::Pass::navigate);
    for (std::size_t i = 0; i < nav.size(); ++i) {
        const sim::FrameLabel label = sim.label(nav[i].camera_to_world, hint, nullptr);
        hint = label.route_s;
        const guidance::Guidance g = guide.update(nav[i].camera_to_world, guidance::PoseQuality::trusted);
        ASSERT_TRUE(g.valid);
        const auto cue = cues.update(nav[i].t, guidance::PoseQuality::trusted, g, std::nullopt);
        score.add(nav[i].t, label, nav[i].camera_to_world.translation(), g, cue);
        if (cue && cue->earcon == "turn_ahead") {
            turns_ahead.push_back({geometry::to_ground(nav[i].camera_to_world.translation()), cue->text});
            ++announced_turn[g.turn_ahead->s];
        }
        // A turn must be announced if the walker was on the route somewhere 2.2-3.8 m before it
        // with nothing else being said (an excursion there, or the "Back on route" at its end, is
        // said instead, and the turn itself follows).
        const bool speaking = nav[i].t < speaking_until || (cue && cue->earcon != "turn_ahead");
        if (g.turn_ahead && !g.off_route && g.turn_ahead->distance_m >= 2.2 &&
            g.turn_ahead->distance_m <= 3.8 && !speaking)
            eligible_turn.insert(g.turn_ahead->s);
        if (cue)
            speaking_until = nav[i].t + cue->text.size() * speech_seconds_per_char;
    }
    // Turns announced ahead, against the route's true corners: every corner of 60 degrees or more
    // once, 1.5-5 m before it, on the right side; no announcement ever names the wrong side of the
    // corner it comes before.
    const std::vector<Eigen::Vector2d> corners = sim::named_route(GetParam().route);
    std::vector<int> announced(corners.size(), 0);
    for (const Announced& a : turns_ahead) {
        std::cerr << GetParam().route << ": \"" << a.text << "\" at (" << a.where.transpose() << ")\n";
        // The corner it is about: of those ahead of where it was said, the one nearest the distance
        // it names ("In 4 metres, ...").
        ASSERT_EQ(a.text.rfind("In ", 0), 0u) << a.text;
        const double named = std::stod(a.text.substr(3));
        std::size_t best = 0;
        double best_gap = 1e9;
        for (std::size_t c = 1; c + 1 < corners.size(); ++c) {
            const Eigen::Vector2d in = corners[c] - corners[c - 1];
            const double gap = std::abs((corners[c] - a.where).norm() - named);
            if ((corners[c] - a.where).dot(in) > 0 && gap < best_gap) {
                best_gap = gap;
                best = c;
            }
        }
        ASSERT_GT(best, 0u) << a.text;
        const double angle = geometry::signed_angle_right(corners[best] - corners[best - 1],
                                                          corners[best + 1] - corners[best]);
        const bool says_right = a.text.find("right") != std::string::npos;
        EXPECT_EQ(says_right, angle > 0) << a.text;
        EXPECT_LE(best_gap, 1.0) << a.text;
        EXPECT_GE(named, 2.0) << a.text;
        EXPECT_LE(named, 4.0) << a.text;
        ++announced[best];
    }
    for (int n : announced)
        EXPECT_LE(n, 1);
    for (double s : eligible_turn)
        EXPECT_EQ(announced_turn[s], 1) << "the turn at " << s << " m";
    for (const auto& [s, n] : announced_turn)
        EXPECT_EQ(n, 1) << "the turn at " << s << " m";
    // Every corner of 60 degrees or more on L and U (no excursion near them) is announced.
    if (GetParam().route == std::string("L") || GetParam().route == std::string("U")) {
        for (std::size_t c = 1; c + 1 < corners.size(); ++c)
            EXPECT_EQ(announced[c], 1) << "corner " << c;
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

// A loop ends where it began. The first fix at the start lies as near the route's last metres as its
// first ones (here nearer, by drift); guidance must start at the start, not say "arrived" or send
// the user along the end's direction.
TEST(Guide, TheFirstFixOnALoopIsAtTheStartNotTheEnd) {
    guidance::Guide guide(
        guidance::Route({{0, 0}, {0, 2}, {0, 4}, {2, 4}, {4, 4}, {4, 2}, {4, 0}, {2, 0}, {0.05, 0}}),
        guidance::GroundFrame::world_y_up());
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = geometry::look_rotation(Eigen::Vector3d(0, 0, 1));  // along the first leg
    pose.translation() = Eigen::Vector3d(0.04, 1.6, 0.0);
    const auto g = guide.update(pose, guidance::PoseQuality::trusted);
    EXPECT_LT(g.route_s, 0.5);
    EXPECT_FALSE(g.arrived);
    EXPECT_EQ(g.next_step, guidance::NextStep::straight);
    // Walking on, the progress stays on the first leg.
    pose.translation() = Eigen::Vector3d(0.0, 1.6, 1.0);
    EXPECT_NEAR(guide.update(pose, guidance::PoseQuality::trusted).route_s, 1.0, 0.2);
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

// At a gap of the route guidance pauses: said once at once (over a turn cue still playing), then
// reminded every 15 s; never "position lost", which would tell the user to stop where they are
// meant to walk on with help; and "next part found" once the pose is back on the route.
TEST(CuePolicy, AGapInTheRouteIsSaidOnceThenRemindedNeverCalledLost) {
    guidance::Guide guide(guidance::Route({{0, 0}, {0, 5}, {0, 10}}), guidance::GroundFrame::world_y_up());
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = geometry::look_rotation(Eigen::Vector3d(1, 0, 0));  // facing away from the route
    pose.translation() = Eigen::Vector3d(0, 1.6, 2.0);
    const auto facing_off = guide.update(pose, guidance::PoseQuality::trusted);
    guidance::CuePolicy cues;
    std::optional<guidance::Cue> turn;
    for (int i = 0; i < 10 && !turn; ++i)
        turn = cues.update(i / 30.0, guidance::PoseQuality::trusted, facing_off, std::nullopt);
    ASSERT_TRUE(turn.has_value());
    EXPECT_EQ(turn->kind, guidance::CueKind::turn);

    guidance::Guidance gap;
    gap.at_gap = true;
    const double t0 = turn->t + 0.05;
    const auto first = cues.update(t0, guidance::PoseQuality::lost, gap, std::nullopt);
    ASSERT_TRUE(first.has_value());
    EXPECT_EQ(first->kind, guidance::CueKind::gap);
    EXPECT_EQ(first->text, "The route has a gap here. Guidance pauses until the next part.");
    int said = 0;
    for (double t = t0 + 0.1; t < t0 + 14.9; t += 1 / 30.0) {
        const auto quiet = cues.update(t, guidance::PoseQuality::lost, gap, std::nullopt);
        said += quiet.has_value();
    }
    EXPECT_EQ(said, 0) << "nothing between the reminders, and never \"position lost\"";
    const auto reminder = cues.update(t0 + 15.0, guidance::PoseQuality::lost, gap, std::nullopt);
    ASSERT_TRUE(reminder.has_value());
    EXPECT_EQ(reminder->kind, guidance::CueKind::gap);
    EXPECT_EQ(reminder->text, "Gap in the route. Guidance paused.");
    // An obstacle still wins over the reminder.
    const auto obstacle = cues.update(t0 + 30.0, guidance::PoseQuality::low_confidence, gap,
                                      guidance::ObstacleWarning{"person", 1.5});
    ASSERT_TRUE(obstacle.has_value());
    EXPECT_EQ(obstacle->kind, guidance::CueKind::obstacle);

    // The next part: localized on its route.
    pose.linear() = geometry::look_rotation(Eigen::Vector3d(0, 0, 1));
    const auto back = cues.update(t0 + 40.0, guidance::PoseQuality::trusted,
                                  guide.update(pose, guidance::PoseQuality::trusted), std::nullopt);
    ASSERT_TRUE(back.has_value());
    EXPECT_EQ(back->kind, guidance::CueKind::relocalized);
    EXPECT_EQ(back->text, "Next part of the route found");
    // Lost later in that part is lost again, said at once.
    const auto lost = cues.update(t0 + 50.0, guidance::PoseQuality::lost, guidance::Guidance{}, std::nullopt);
    ASSERT_TRUE(lost.has_value());
    EXPECT_EQ(lost->kind, guidance::CueKind::lost);
}

// Obstacles: the repeat interval keeps one obstacle from being said over and over, but another one
// is said at once, and so is the same one when it has come to half the distance it was said at.
TEST(CuePolicy, ANewObstacleIsSaidAtOnceTheSameOneNotRepeated) {
    guidance::Guide guide(guidance::Route({{0, 0}, {0, 5}, {0, 10}}, {.smoothing_half_window = 0}),
                          guidance::GroundFrame::world_y_up());
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = geometry::look_rotation(Eigen::Vector3d(0, 0, 1));
    pose.translation() = Eigen::Vector3d(0, 1.6, 1.0);
    const auto g = guide.update(pose, guidance::PoseQuality::trusted);
    guidance::CuePolicy cues;
    const guidance::ObstacleWarning dog{"dog", 2.4, {0, 3.4}}, dog_nearer{"dog", 2.0, {0.1, 3.4}},
        dog_close{"dog", 1.1, {0.1, 3.4}}, person{"person", 2.2, {0, 6.0}};
    auto said = [&](double t, const guidance::ObstacleWarning& w) {
        const auto c = cues.update(t, guidance::PoseQuality::trusted, g, w);
        return c && c->kind == guidance::CueKind::obstacle ? c->text : std::string();
    };
    EXPECT_EQ(said(0.0, dog), "dog ahead, 2 metres");
    EXPECT_EQ(said(1.5, dog_nearer), "");                   // the same dog, a little nearer
    EXPECT_EQ(said(2.0, dog_close), "dog ahead, 1 metre");  // half the distance it was said at
    EXPECT_EQ(said(2.5, dog_close), "");
    EXPECT_EQ(said(3.0, person), "person ahead, 2 metres");  // another obstacle: at once
    EXPECT_EQ(said(3.5, person), "");
    EXPECT_EQ(said(7.5, person), "person ahead, 2 metres");  // the interval has passed
}

// Turns said three ways. Clock face: ahead is 12, right 3, behind 6, left 9, rounded to the hour;
// degrees rounded to 10; plain words say only the side.
TEST(CuePolicy, DirectionsInWordsClockFaceOrDegrees) {
    using guidance::DirectionWords;
    EXPECT_EQ(guidance::say_turn(-90, DirectionWords::words, false), "turn left");
    EXPECT_EQ(guidance::say_turn(28, DirectionWords::words, true), "bear right");
    EXPECT_EQ(guidance::say_turn(170, DirectionWords::words, false), "turn around");
    EXPECT_EQ(guidance::say_turn(-90, DirectionWords::clock, false), "turn to 9 o'clock");
    EXPECT_EQ(guidance::say_turn(90, DirectionWords::clock, false), "turn to 3 o'clock");
    EXPECT_EQ(guidance::say_turn(-25, DirectionWords::clock, true), "bear to 11 o'clock");
    EXPECT_EQ(guidance::say_turn(50, DirectionWords::clock, false), "turn to 2 o'clock");
    EXPECT_EQ(guidance::say_turn(-178, DirectionWords::clock, false), "turn to 6 o'clock");
    EXPECT_EQ(guidance::say_turn(4, DirectionWords::clock, true), "bear to 12 o'clock");
    EXPECT_EQ(guidance::say_turn(-87, DirectionWords::degrees, false), "turn left 90 degrees");
    EXPECT_EQ(guidance::say_turn(42, DirectionWords::degrees, false), "turn right 40 degrees");
    EXPECT_EQ(guidance::say_turn(171, DirectionWords::degrees, false), "turn around");
    EXPECT_EQ(guidance::direction_words_from("clock"), DirectionWords::clock);
    EXPECT_FALSE(guidance::direction_words_from("compass").has_value());

    // The turn cue itself follows the chosen style: facing +z with the route going off to -x (right).
    guidance::Guide guide(guidance::Route({{0, 0}, {0, 0.1}, {-5, 0.1}}, {.smoothing_half_window = 0}),
                          guidance::GroundFrame::world_y_up());
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = geometry::look_rotation(Eigen::Vector3d(0, 0, 1));
    pose.translation() = Eigen::Vector3d(0, 1.6, 0.1);
    guidance::CuePolicyOptions clock;
    clock.directions = DirectionWords::clock;
    guidance::CuePolicy cues(clock);
    std::optional<guidance::Cue> said;
    for (int i = 0; i < 10 && !said; ++i)
        said = cues.update(i / 30.0, guidance::PoseQuality::trusted,
                           guide.update(pose, guidance::PoseQuality::trusted), std::nullopt);
    ASSERT_TRUE(said.has_value());
    EXPECT_EQ(said->text, "Turn to 3 o'clock");
    EXPECT_GT(said->pan, 0);
}

// A walked corner leaves two or three vertices after simplification: they make one turn, at the
// corner, of the corner's angle; a gentle bend is not a turn.
TEST(Route, TurnPointsOfARoundedCorner) {
    std::vector<Eigen::Vector2d> pts;
    for (double z = 0; z < 5.0; z += 0.3)
        pts.emplace_back(0, z);
    for (int k = 0; k <= 6; ++k) {  // quarter circle of radius 1 m, turning right (towards -x)
        const double a = k * M_PI / 12;
        pts.emplace_back(-1 + std::cos(a), 5 + std::sin(a));
    }
    for (double x = -1.3; x > -6.0; x -= 0.3)
        pts.emplace_back(x, 6);
    for (double x = -6.0, z = 6.0; x > -12.0; x -= 0.3, z += 0.3 * std::tan(10 * M_PI / 180))
        pts.emplace_back(x, z);  // then a 10 degree bend to the right... of the route's own heading
    const guidance::Route route(pts, {.smoothing_half_window = 0});
    ASSERT_EQ(route.turn_points().size(), 1u);
    const guidance::TurnPoint& t = route.turn_points()[0];
    EXPECT_NEAR(t.angle_deg, 90, 8);
    EXPECT_NEAR(t.s, 5.0 + M_PI / 4, 0.6);  // the middle of the arc
}

// A turn of the route is announced once, a few metres ahead, and the turn itself still follows.
TEST(CuePolicy, ATurnIsAnnouncedAheadThenSaid) {
    guidance::Guide guide(guidance::Route({{0, 0}, {0, 6}, {-5, 6}}, {.smoothing_half_window = 0}),
                          guidance::GroundFrame::world_y_up());
    guidance::CuePolicy cues;
    std::vector<std::pair<double, std::string>> said;  // (z, text)
    for (int i = 0; i <= 200; ++i) {
        const double z = i * 0.03;  // walking along +z at 0.9 m/s up to the corner
        Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
        pose.linear() = geometry::look_rotation(Eigen::Vector3d(0, 0, 1));
        pose.translation() = Eigen::Vector3d(0, 1.6, z);
        const auto g = guide.update(pose, guidance::PoseQuality::trusted);
        if (auto c = cues.update(i / 30.0, guidance::PoseQuality::trusted, g, std::nullopt))
            said.emplace_back(z, c->text);
    }
    ASSERT_GE(said.size(), 2u);
    EXPECT_EQ(said[0].second, "In 4 metres, turn right");
    EXPECT_NEAR(said[0].first, 2.0, 0.1);
    // The turn itself near the corner ("Bear right" first when the look-ahead only starts to see it).
    EXPECT_TRUE(said[1].second == "Turn right" || said[1].second == "Bear right") << said[1].second;
    EXPECT_GT(said[1].first, 4.0);
    for (std::size_t i = 2; i < said.size(); ++i)
        EXPECT_EQ(said[i].second.find("In "), std::string::npos) << "announced twice";
}

// Lost for a while, the user is asked to turn slowly on the spot toward where the route went from
// the last place known (near a corner: the corner's side), so that the camera sweeps views the map
// has; lost walking straight along the route, the reminder stays "stop and wait". The first cue
// is always "stop".
TEST(CuePolicy, StillLostNearACornerTheReminderAsksForASlowTurnTowardIt) {
    auto lost_cues = [](const guidance::Route& route, double last_z) {
        guidance::Guide guide(route, guidance::GroundFrame::world_y_up());
        guidance::CuePolicy cues;
        double t = 0;
        for (double z = 0; z <= last_z; z += 0.03, t += 1 / 30.0) {
            Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
            pose.linear() = geometry::look_rotation(Eigen::Vector3d(0, 0, 1));
            pose.translation() = Eigen::Vector3d(0, 1.6, z);
            cues.update(t, guidance::PoseQuality::trusted, guide.update(pose, guidance::PoseQuality::trusted),
                        std::nullopt);
        }
        std::vector<guidance::Cue> said;
        for (int i = 0; i < 12 * 30; ++i, t += 1 / 30.0) {
            if (auto c = cues.update(t, guidance::PoseQuality::lost, guidance::Guidance{}, std::nullopt))
                said.push_back(*c);
        }
        return said;
    };
    const auto at_corner =
        lost_cues(guidance::Route({{0, 0}, {0, 6}, {-5, 6}}, {.smoothing_half_window = 0}), 4.5);
    ASSERT_GE(at_corner.size(), 2u);
    EXPECT_EQ(at_corner[0].text, "Position lost. Stop and wait.");
    for (std::size_t i = 1; i < at_corner.size(); ++i) {
        EXPECT_EQ(at_corner[i].kind, guidance::CueKind::lost);
        EXPECT_EQ(at_corner[i].text, "Still lost. Turn slowly right");  // the corner turns right
        EXPECT_GT(at_corner[i].pan, 0);
        // The first reminder once the user has stopped, the next ones at the repeat interval.
        EXPECT_NEAR(at_corner[i].t - at_corner[i - 1].t, i == 1 ? 2.0 : 4.0, 0.05);
    }
    const auto straight = lost_cues(guidance::Route({{0, 0}, {0, 20}}), 4.5);
    ASSERT_GE(straight.size(), 2u);
    for (const guidance::Cue& c : straight)
        EXPECT_EQ(c.text, "Position lost. Stop and wait.");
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

// Obstacle depth from two views of the features in its box: a board 3 m ahead with a wall 8 m behind
// it, seen from where the user is and from 0.4 m back. The near quantile finds the board, not the
// wall, even with half the box's features on the wall.
TEST(ObstacleDepth, TriangulatesTheBoardNotTheWallBehindIt) {
    const camera::PinholeCamera cam(500, 500, 320, 240, 640, 480);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1, 1);
    std::vector<Eigen::Vector3d> points;
    for (int i = 0; i < 60; ++i)
        points.emplace_back(0.3 * u(rng), 1.2 + 0.5 * u(rng), 3.0);  // the board, 3 m ahead
    for (int i = 0; i < 60; ++i)
        points.emplace_back(0.8 * u(rng), 1.2 + 1.0 * u(rng), 8.0);  // the wall
    auto pose_at = [](double z) {
        Eigen::Isometry3d p = Eigen::Isometry3d::Identity();
        p.linear() = geometry::look_rotation(Eigen::Vector3d(0, 0, 1));
        p.translation() = Eigen::Vector3d(0, 1.2, z);
        return p;
    };
    auto view = [&](const Eigen::Isometry3d& camera_to_world) {
        feature::Features f;
        std::mt19937 d(11);  // the same descriptor for the same point in both views
        for (const Eigen::Vector3d& p : points) {
            feature::Descriptor desc;
            for (auto& w : desc)
                w = (static_cast<std::uint64_t>(d()) << 32) | d();
            const Eigen::Vector2d px = cam.project(camera_to_world.inverse() * p);
            f.keypoints.emplace_back(static_cast<float>(px.x()), static_cast<float>(px.y()), 31.f);
            f.descriptors.push_back(desc);
            f.undistorted.push_back(px);
        }
        return f;
    };
    const Eigen::Isometry3d now = pose_at(0.0), before = pose_at(-0.4);
    const feature::Features fn = view(now), fb = view(before);
    // The box of the board in the current view (the wall shows through its margins and beyond).
    const Eigen::Vector2d tl = cam.project(now.inverse() * Eigen::Vector3d(0.45, 1.9, 3.0));
    const Eigen::Vector2d br = cam.project(now.inverse() * Eigen::Vector3d(-0.45, 0.5, 3.0));
    const guidance::ImageBox box{std::min(tl.x(), br.x()), std::min(tl.y(), br.y()),
                                 std::abs(br.x() - tl.x()), std::abs(br.y() - tl.y())};
    const auto depth = guidance::obstacle_from_features(cam, {now, &fn}, {before, &fb}, box);
    ASSERT_TRUE(depth.has_value());
    EXPECT_GE(depth->points, 40);
    EXPECT_NEAR(depth->point.z(), 3.0, 0.05);
    // Standing still there is no baseline: nothing rather than a guess.
    EXPECT_FALSE(guidance::obstacle_from_features(cam, {now, &fn}, {now, &fn}, box).has_value());
    // The direction is the box centre's, on the board's axis (x = 0, 3 m ahead), wherever on the
    // board the point at the chosen distance lies.
    const Eigen::Vector3d to_board = (Eigen::Vector3d(0, 1.2, 3.0) - now.translation()).normalized();
    EXPECT_GT(depth->bearing.dot(to_board), std::cos(0.5 * std::numbers::pi / 180));
}

// Obstacle tracks: a person walked towards at 1 m/s, seen at 10 Hz, with one run placed at a fifth
// of its distance and one false detection elsewhere.
TEST(ObstacleTracks, OneBadRunNeitherStartsNorMovesAWarning) {
    guidance::ObstacleTracks tracks;
    const Eigen::Vector2d person(0.0, 5.0);
    // First sight: a track, not yet confirmed (the detector may have seen a person in a tile).
    auto r = tracks.update(0.0, {person});
    ASSERT_EQ(r.size(), 1u);
    EXPECT_FALSE(r[0].confirmed);
    const int id = r[0].id;
    r = tracks.update(0.1, {person});
    EXPECT_TRUE(r[0].confirmed);
    EXPECT_EQ(r[0].id, id);
    EXPECT_NEAR((r[0].ground - person).norm(), 0.0, 1e-12);
    // A placement far off (wrong matches in a turn) starts its own unconfirmed track; the person's
    // track, seen in the same run, keeps its place.
    r = tracks.update(0.2, {Eigen::Vector2d(0.0, 1.0), person + Eigen::Vector2d(0.05, 0.0)});
    ASSERT_EQ(r.size(), 2u);
    EXPECT_NE(r[0].id, id);
    EXPECT_FALSE(r[0].confirmed);
    EXPECT_EQ(r[1].id, id);
    EXPECT_TRUE(r[1].confirmed);
    EXPECT_NEAR((r[1].ground - person).norm(), 0.0, 0.05);
    // An outlier within the gate continues the track but the median of three does not follow it.
    r = tracks.update(0.3, {person + Eigen::Vector2d(0.0, -0.7)});
    EXPECT_EQ(r[0].id, id);
    EXPECT_NEAR((r[0].ground - person).norm(), 0.0, 0.051);
    // Not seen for longer than forget_s: the next sighting starts afresh, unconfirmed.
    r = tracks.update(1.5, {person});
    EXPECT_NE(r[0].id, id);
    EXPECT_FALSE(r[0].confirmed);
    EXPECT_EQ(tracks.size(), 1u);
}

TEST(ObstacleTracks, TwoObstaclesSideBySideKeepTheirOwnTracks) {
    guidance::ObstacleTracks tracks;
    const Eigen::Vector2d a(-0.6, 4.0), b(0.6, 4.0);
    const auto first = tracks.update(0.0, {a, b});
    ASSERT_EQ(first.size(), 2u);
    EXPECT_NE(first[0].id, first[1].id);
    // Reported in the other order, each continues its own track.
    const auto next = tracks.update(0.1, {b + Eigen::Vector2d(0, -0.1), a + Eigen::Vector2d(0, -0.1)});
    EXPECT_EQ(next[0].id, first[1].id);
    EXPECT_EQ(next[1].id, first[0].id);
    EXPECT_TRUE(next[0].confirmed && next[1].confirmed);
}

}  // namespace
}  // namespace blindnav
