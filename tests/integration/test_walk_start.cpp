// A recording that begins with the helper turning on the spot (issue 31): a pure rotation gives
// no parallax, so no map may be made from it, and one must be made within a second of walking
// off. The realistic preset's start (90 degrees at 60 deg/s, no gait while standing) with the
// clean camera: its rolling shutter is measured apart (docs/measurements.md), it still bends maps.
// Before the pure-rotation test fitted its rotation robustly (solve::rotation_residual_px), a map
// was made at frame 15 of this turn and the route began with a gap (2.9 % ATE over both parts).
#include <iostream>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "core/eval/trajectory_error.hpp"
#include "core/session/route_session.hpp"
#include "core/sim/preset.hpp"
#include "core/sim/route.hpp"
#include "core/sim/simulation.hpp"
#include "tests/support/recorded_route.hpp"
#include "tests/support/test_support.hpp"

namespace blindnav {
namespace {

TEST(WalkStart, ATurnOnTheSpotFirstMapsWithinASecondOfWalkingOff) {
    sim::SimPreset preset = sim::sim_preset("realistic");
    for (const std::string& hardship : sim::hardship_names()) {
        if (hardship != "start_turn")
            preset = preset.without(hardship);
    }
    sim::SceneSpec spec;
    spec.route = sim::named_route("L");
    spec.seed = 1;
    sim::Simulation simulation(preset.applied_to(spec), preset.camera,
                               sim::load_photos(test::shared_path("photos").string()), preset.effects);
    io::Trajectory truth;
    const auto rec = test::record_pass(simulation, {.sequential = true}, &truth);

    std::size_t walking_from = 0;
    for (std::size_t i = 1; i < truth.size() && walking_from == 0; ++i) {
        if ((truth[i].camera_to_world.translation() - truth[0].camera_to_world.translation()).norm() > 0.05)
            walking_from = i;
    }
    long first_live = -1;
    std::size_t after = 0, posed_after = 0;
    for (const slam::FrameRecord& f : rec->frames()) {
        const bool ok = f.state == slam::TrackingState::ok;
        if (first_live < 0 && ok && !f.backfilled)
            first_live = static_cast<long>(f.index);
        if (first_live >= 0) {
            ++after;
            posed_after += ok;
        }
    }
    io::Trajectory estimate;
    for (const auto& [stamp, pose] : rec->trajectory())
        estimate.push_back({stamp.seconds(), pose});
    ASSERT_GE(estimate.size(), 3u);
    const double ate = eval::absolute_trajectory_error(truth, estimate, {}).stats.rmse;
    const double length = simulation.recorded_path().length();
    std::cerr << "turn on the spot for " << simulation.plan(sim::Pass::record).standing_s()
              << " s: walking from frame " << walking_from << ", map at frame " << first_live << ", "
              << posed_after << "/" << after << " posed after, ATE " << 100 * ate / length << " %, "
              << rec->segments().started << " segment(s) started\n";
    ASSERT_GT(walking_from, 30u) << "the walk should begin with the turn";
    ASSERT_GE(first_live, 0) << "no map";
    EXPECT_LE(static_cast<double>(first_live), static_cast<double>(walking_from) + simulation.camera().fps)
        << "the map came more than a second after walking off";
    EXPECT_GE(static_cast<double>(posed_after), 0.98 * static_cast<double>(after));
    EXPECT_LE(ate, 0.003 * length);
    EXPECT_EQ(rec->segments().unjoined, 0);
    EXPECT_EQ(session::route_gaps(rec->map()), 0u) << "the route must not begin with a gap";
}

}  // namespace
}  // namespace blindnav
