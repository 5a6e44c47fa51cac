// A route recorded through a rolling shutter (the realistic preset's 30 ms readout, its other
// hardships off): frames are corrected for the head's rotation during the readout
// (slam::ReadoutCorrection), and the map keeps the readout and each keyframe's rate. U seed 3:
// 1.92 % ATE when the readout is ignored, 0.33 % corrected, 0.28 % with no rolling shutter at all
// (docs/measurements.md, "Rolling shutter").
#include <iostream>

#include <gtest/gtest.h>

#include "core/eval/trajectory_error.hpp"
#include "core/mapfile/map_file.hpp"
#include "core/sim/preset.hpp"
#include "core/sim/route.hpp"
#include "core/sim/simulation.hpp"
#include "tests/support/recorded_route.hpp"
#include "tests/support/test_support.hpp"

namespace blindnav {
namespace {

TEST(RollingShutterRoute, ATurningWalkIsMappedAsWithAGlobalShutter) {
    const sim::SimPreset preset = sim::sim_preset("realistic").with_only({"rolling_shutter"});
    sim::SceneSpec spec;
    spec.route = sim::named_route("U");
    spec.seed = 3;
    sim::Simulation simulation(preset.applied_to(spec), preset.camera,
                               sim::load_photos(test::shared_path("photos").string()), preset.effects);
    ASSERT_GT(simulation.camera_settings().readout_s, 0.02);
    io::Trajectory truth;
    const auto rec = test::record_pass(simulation, {.sequential = true}, &truth);
    io::Trajectory estimate;
    for (const auto& [stamp, pose] : rec->trajectory())
        estimate.push_back({stamp.seconds(), pose});
    ASSERT_GE(estimate.size(), truth.size() * 98 / 100);
    const double ate = eval::absolute_trajectory_error(truth, estimate, {}).stats.rmse;
    const double length = simulation.recorded_path().length();
    std::cerr << estimate.size() << "/" << truth.size() << " posed, ATE " << 100 * ate / length << " %\n";
    EXPECT_LE(ate, 0.006 * length);  // ignoring the readout: 1.9 %

    // The map keeps the readout, and the rates its keyframes were corrected for: a turn's
    // keyframes turned at over 1 rad/s.
    const std::vector<std::uint8_t> bytes = mapfile::encode(simulation.camera_settings(), rec->map());
    const mapfile::RouteMap loaded = mapfile::decode(bytes.data(), bytes.size(), "mem");
    EXPECT_EQ(loaded.settings.readout_s, simulation.camera_settings().readout_s);
    double fastest = 0;
    for (data::KeyframeId id : loaded.map->keyframes_in_order())
        fastest = std::max(fastest, loaded.map->keyframe(id)->angular_velocity().norm());
    EXPECT_GT(fastest, 1.0);
}

}  // namespace
}  // namespace blindnav
