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

struct StartMeasure {
    std::size_t walking_from = 0;      // first frame 5 cm from the start (truth)
    long first_live = -1;              // the frame the first map was made at
    double first_baseline_m = -1;      // true distance between the first map's two frames
    double reference_rate_deg_s = -1;  // the head's true turn rate at the first map's reference
    std::size_t after = 0, posed_after = 0;
    double ate_share = 0;  // ATE over the route's length
    int unjoined = 0;
    std::size_t gaps = 0;
    double fps = 0;
};

// Records the L route, seed 1, under the realistic preset with only the named hardships.
StartMeasure record_start(const std::vector<std::string>& hardships) {
    const sim::SimPreset preset = sim::sim_preset("realistic").with_only(hardships);
    sim::SceneSpec spec;
    spec.route = sim::named_route("L");
    spec.seed = 1;
    sim::Simulation simulation(preset.applied_to(spec), preset.camera,
                               sim::load_photos(test::shared_path("photos").string()), preset.effects);
    io::Trajectory truth;
    const auto rec = test::record_pass(simulation, {.sequential = true}, &truth);

    StartMeasure m;
    for (std::size_t i = 1; i < truth.size() && m.walking_from == 0; ++i) {
        if ((truth[i].camera_to_world.translation() - truth[0].camera_to_world.translation()).norm() > 0.05)
            m.walking_from = i;
    }
    long first_reference = -1;
    for (const slam::FrameRecord& f : rec->frames()) {
        const bool ok = f.state == slam::TrackingState::ok;
        if (m.first_live < 0 && ok && !f.backfilled)
            m.first_live = static_cast<long>(f.index);
        if (m.first_live >= 0) {
            ++m.after;
            m.posed_after += ok;
        }
    }
    // The first map's reference frame: localized afterwards at exactly the first keyframe's pose.
    for (const slam::FrameRecord& f : rec->frames()) {
        if (f.backfilled && static_cast<long>(f.index) < m.first_live &&
            f.camera_from_reference.isApprox(Eigen::Isometry3d::Identity(), 1e-12))
            first_reference = static_cast<long>(f.index);
    }
    if (first_reference >= 0 && m.first_live >= 0 && static_cast<std::size_t>(m.first_live) < truth.size()) {
        m.first_baseline_m = (truth[static_cast<std::size_t>(m.first_live)].camera_to_world.translation() -
                              truth[static_cast<std::size_t>(first_reference)].camera_to_world.translation())
                                 .norm();
    }
    if (first_reference > 0 && static_cast<std::size_t>(first_reference) + 1 < truth.size()) {
        const auto& before = truth[static_cast<std::size_t>(first_reference) - 1];
        const auto& after = truth[static_cast<std::size_t>(first_reference) + 1];
        const Eigen::AngleAxisd turn(before.camera_to_world.linear().transpose() *
                                     after.camera_to_world.linear());
        m.reference_rate_deg_s = turn.angle() * 180.0 / M_PI / (after.t - before.t);
    }
    io::Trajectory estimate;
    for (const auto& [stamp, pose] : rec->trajectory())
        estimate.push_back({stamp.seconds(), pose});
    if (estimate.size() >= 3) {
        m.ate_share = eval::absolute_trajectory_error(truth, estimate, {}).stats.rmse /
                      simulation.recorded_path().length();
    }
    m.unjoined = rec->segments().unjoined;
    m.fps = simulation.camera().fps;
    m.gaps = session::route_gaps(rec->map());
    std::cerr << "turn on the spot for " << simulation.plan(sim::Pass::record).standing_s()
              << " s: walking from frame " << m.walking_from << ", map at frame " << m.first_live
              << " from frame " << first_reference << " (" << m.first_baseline_m << " m apart, turning "
              << m.reference_rate_deg_s << " deg/s there), " << m.posed_after << "/" << m.after
              << " posed after, ATE " << 100 * m.ate_share << " %, " << rec->segments().started
              << " segment(s) started\n";
    return m;
}

void expect_a_good_start(const StartMeasure& m) {
    ASSERT_GT(m.walking_from, 30u) << "the walk should begin with the turn";
    ASSERT_GE(m.first_live, 0) << "no map";
    EXPECT_LE(static_cast<double>(m.first_live), static_cast<double>(m.walking_from) + m.fps)
        << "the map came more than a second after walking off";
    EXPECT_GT(m.first_baseline_m, 0.02) << "the first map was made from a turn on the spot";
    EXPECT_GE(static_cast<double>(m.posed_after), 0.98 * static_cast<double>(m.after));
    EXPECT_LE(m.ate_share, 0.003);
    EXPECT_EQ(m.unjoined, 0);
    EXPECT_EQ(m.gaps, 0u) << "the route must not begin with a gap";
}

TEST(WalkStart, ATurnOnTheSpotFirstMapsWithinASecondOfWalkingOff) {
    expect_a_good_start(record_start({"start_turn"}));
}

// The same turn read by a rolling shutter (90 deg/s at its fastest over a 30 ms readout): what the
// correction of the rows got wrong passed for parallax, and a map was made from the turn itself
// (solve::TwoViewOptions::min_skew_residual_share), or from a reference read at the turn's fastest
// (Tracker::turned_slower_than_reference).
TEST(WalkStart, ATurnReadByARollingShutterIsNotTakenForAStep) {
    const StartMeasure m = record_start({"start_turn", "rolling_shutter"});
    expect_a_good_start(m);
    // Before 2026-12-25: the map at frame 47 from a reference read at frame 27, turning 86 deg/s.
    EXPECT_LT(m.reference_rate_deg_s, 20.0) << "the first map's reference was read turning fast";
}

}  // namespace
}  // namespace blindnav
