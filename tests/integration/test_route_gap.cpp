// A route whose recording has a stretch no map covers: a hand over the lens for 10 s while the
// helper walks on 12 m of a 30 m corridor. Tracking is lost for good, the walk goes on in a map
// segment of its own, and since nothing is walked twice the two never meet. The saved map keeps
// both parts with the gap between them (issue 31): the route is planned in two legs and the gap
// said where it is, and a blind walker guided along it hears guidance pause at the gap (never
// "position lost", which would tell them to stop), hears it go on in the second part, and arrives.
#include <algorithm>
#include <iostream>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "core/eval/trajectory_error.hpp"
#include "core/geometry/ground_plane.hpp"
#include "core/session/navigation_session.hpp"
#include "core/session/recording.hpp"
#include "core/session/route_session.hpp"
#include "core/sim/simulation.hpp"
#include "tests/support/recorded_route.hpp"
#include "tests/support/test_support.hpp"

namespace blindnav {
namespace {

constexpr double kBlackoutFromS = 5.0, kBlackoutSeconds = 10.0;

sim::SceneSpec corridor_scene() {
    sim::SceneSpec spec;
    spec.name = "gap_corridor";
    spec.route = {{0, 0}, {0, 22}, {-8, 22}};
    spec.walker.record_speed = 1.2;
    spec.walker.navigate_speed = 1.1;
    spec.walker.excursions = std::vector<sim::Excursion>{};  // the walk stays on the route
    spec.obstacles = std::vector<sim::Obstacle>{};
    spec.seed = 3;
    return spec;
}

TEST(RouteGap, ATenSecondBlackoutLeavesTwoPartsTheGapIsStoredSaidAndGuidedAcross) {
    sim::Simulation simulation(corridor_scene(), {}, sim::load_photos(test::shared_path("photos").string()));
    const camera::CameraSettings settings = test::camera_settings(simulation);

    // The record pass with the lens covered from 5 s to 15 s.
    slam::Recorder recorder(settings, {.sequential = true});
    const auto& record_truth = simulation.samples(sim::Pass::record);
    io::Trajectory truth;
    cv::Mat grey;
    std::size_t dark = 0;
    double gap_starts_m = 0, walked_m = 0;
    for (std::size_t i = 0; i < simulation.frame_count(sim::Pass::record); ++i) {
        const sim::RenderedFrame f = simulation.frame(sim::Pass::record, i);
        if (i > 0)
            walked_m += (record_truth[i].camera_to_world.translation() -
                         record_truth[i - 1].camera_to_world.translation())
                            .norm();
        const bool covered = f.t >= kBlackoutFromS && f.t < kBlackoutFromS + kBlackoutSeconds;
        if (covered && dark++ == 0)
            gap_starts_m = walked_m;
        cv::cvtColor(f.bgr, grey, cv::COLOR_BGR2GRAY);
        if (covered)
            grey.setTo(0);
        recorder.process(grey, Timestamp::from_seconds(f.t));
        truth.push_back({Timestamp::from_seconds(f.t).seconds(), f.camera_to_world});
    }
    recorder.finish();

    std::size_t others = 0, posed = 0, dark_posed = 0;
    for (const slam::FrameRecord& f : recorder.frames()) {
        const double t = f.stamp.seconds();
        const bool covered = t >= kBlackoutFromS && t < kBlackoutFromS + kBlackoutSeconds;
        (covered ? dark_posed : posed) += f.state == slam::TrackingState::ok;
        others += !covered;
    }
    const slam::SegmentReport& segments = recorder.segments();
    std::cerr << "10 s blackout: " << posed << "/" << others << " other frames posed, segments started "
              << segments.started << ", unjoined " << segments.unjoined << "\n";
    EXPECT_EQ(dark_posed, 0u) << "a black frame got a pose";
    EXPECT_GE(static_cast<double>(posed), 0.95 * static_cast<double>(others)) << "the rest is mapped";
    ASSERT_EQ(segments.unjoined, 1) << "two parts that never met";
    EXPECT_EQ(segments.dropped, 0);
    // Each part, aligned to the truth by itself, is as good as a whole route.
    std::set<int> parts;
    for (const slam::FrameRecord& f : recorder.frames()) {
        if (f.state == slam::TrackingState::ok)
            parts.insert(f.segment);
    }
    ASSERT_EQ(parts.size(), 2u);
    for (int part : parts) {
        io::Trajectory estimate;
        for (const auto& [stamp, pose] : recorder.trajectory(part))
            estimate.push_back({stamp.seconds(), pose});
        const double ate = eval::absolute_trajectory_error(truth, estimate, {}).stats.rmse;
        std::cerr << "  part in segment " << part << ": " << estimate.size() << " frames, ATE " << 1000 * ate
                  << " mm\n";
        EXPECT_LE(ate, 0.003 * walked_m);
    }

    // Saved and loaded as the daemon does: two legs, the gap where the lens was covered.
    test::TempDir dir;
    session::save_recording(recorder, settings, dir.file("route.map"));
    const auto loaded = session::load_map(dir.file("route.map"), settings);
    const session::RoutePlan plan = session::route_plan(*loaded->file.map, 1.6, false, "route.map");
    ASSERT_EQ(plan.legs.size(), 2u);
    std::cerr << "  legs of " << plan.legs[0].geometry.route.length() << " m and "
              << plan.legs[1].geometry.route.length() << " m, " << plan.legs[1].gap_before_s
              << " s apart; gap walked from " << gap_starts_m << " m\n";
    EXPECT_NEAR(plan.legs[1].start_m, gap_starts_m, 1.0);
    EXPECT_NEAR(plan.legs[1].gap_before_s, kBlackoutSeconds, 1.0);
    EXPECT_NEAR(plan.legs[1].geometry.route.length(), walked_m - gap_starts_m - 1.2 * kBlackoutSeconds,
                0.1 * walked_m);
    const auto sentences = session::gap_sentences(plan);
    ASSERT_EQ(sentences.size(), 1u);
    EXPECT_EQ(sentences[0], "The route has a gap after " + std::to_string(std::lround(plan.legs[1].start_m)) +
                                " metres: walk that part again.");

    // The navigate pass, guided only by what the session says.
    session::NavigationSession navigation(*loaded, plan);
    std::vector<guidance::Cue> cues;
    std::size_t in_second_leg = 0;
    double worst_lateral_error_m = 0;
    const geometry::Polyline2d& true_path = simulation.recorded_path();
    for (std::size_t i = 0; i < simulation.frame_count(sim::Pass::navigate); ++i) {
        const sim::RenderedFrame f = simulation.frame(sim::Pass::navigate, i);
        cv::cvtColor(f.bgr, grey, cv::COLOR_BGR2GRAY);
        const session::NavigationStep s = navigation.step(grey, f.t);
        if (s.cue)
            cues.push_back(*s.cue);
        // Along the second part (before its start, lateral is the distance to the start point).
        if (navigation.leg() == 1 && s.guidance.valid && s.guidance.route_s > 0.5 &&
            s.guidance.route_left > 0.5) {
            ++in_second_leg;
            // How far off the route guidance believes the walker is, against how far off it is.
            const double true_lateral =
                true_path.project(geometry::to_ground(f.camera_to_world.translation())).distance;
            worst_lateral_error_m =
                std::max(worst_lateral_error_m, std::abs(s.guidance.lateral_m - true_lateral));
        }
    }
    auto first_of = [&](guidance::CueKind kind, std::size_t from = 0) -> std::optional<std::size_t> {
        for (std::size_t k = from; k < cues.size(); ++k) {
            if (cues[k].kind == kind)
                return k;
        }
        return std::nullopt;
    };
    for (const guidance::Cue& c : cues)
        std::cerr << "  " << c.t << " s: " << c.text << "\n";
    const auto gap = first_of(guidance::CueKind::gap);
    ASSERT_TRUE(gap.has_value()) << "the gap was never said";
    const auto resumed = first_of(guidance::CueKind::relocalized, *gap);
    ASSERT_TRUE(resumed.has_value()) << "guidance never went on after the gap";
    EXPECT_EQ(cues[*resumed].text, "Next part of the route found");
    for (std::size_t k = *gap; k < *resumed; ++k)
        EXPECT_NE(cues[k].kind, guidance::CueKind::lost) << "\"" << cues[k].text << "\" at the gap";
    const auto arrived_early = first_of(guidance::CueKind::arrived);
    EXPECT_TRUE(!arrived_early || *arrived_early > *resumed) << "arrived said at the end of the first part";
    EXPECT_TRUE(first_of(guidance::CueKind::arrived, *resumed).has_value()) << "never arrived";
    std::cerr << "  second part guided on " << in_second_leg << " frames, lateral distance off by at most "
              << worst_lateral_error_m << " m\n";
    EXPECT_GT(in_second_leg, 200u);  // 10.7 m at 1.1 m/s: 290 frames
    EXPECT_LT(worst_lateral_error_m, 0.3);
}

}  // namespace
}  // namespace blindnav
