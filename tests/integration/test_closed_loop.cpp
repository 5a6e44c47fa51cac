// Closed-loop walks (core/trial): a simulated blind walker on the L route, guided only by what
// the navigate session says in the map recorded from the route's record pass, must arrive; without
// guidance it must not (the route turns, and nothing tells it where).

#include <string>

#include <gtest/gtest.h>

#include "core/mapfile/map_file.hpp"
#include "core/session/navigation_session.hpp"
#include "core/session/route_session.hpp"
#include "core/sim/materials.hpp"
#include "core/sim/simulation.hpp"
#include "core/trial/closed_loop.hpp"
#include "tests/support/recorded_route.hpp"
#include "tests/support/test_support.hpp"

namespace blindnav {
namespace {

class ClosedLoop : public ::testing::Test {
  protected:
    void SetUp() override {
        photos_ = test::shared_path("photos");
        if (photos_.empty())
            GTEST_SKIP() << "../shared/photos is absent: the recorded routes use its textures; closed-loop "
                            "walk skipped";
        sim_ = std::make_unique<sim::Simulation>(test::route_scene("L"), sim::SimCamera{},
                                                 sim::load_photos(photos_.string()));
        mapfile::write_atomically(dir_.file("route.map"), test::recorded_route("L", *sim_).map_file);
        loaded_ = session::load_map(dir_.file("route.map"), sim_->camera_settings());
    }

    trial::TrialResult walk(std::uint64_t seed, bool guided) {
        session::NavigationOptions options;
        options.with_detections = false;
        session::NavigationSession navigation(
            *loaded_, session::route_plan(*loaded_->file.map, 1.6, false, "L"), options);
        return trial::run_trial(*sim_, navigation, trial::WalkerTraits::random(seed), seed,
                                {.guided = guided});
    }

    std::filesystem::path photos_;
    test::TempDir dir_;
    std::unique_ptr<sim::Simulation> sim_;
    std::unique_ptr<session::LoadedMap> loaded_;
};

TEST_F(ClosedLoop, AGuidedWalkerArrivesOnTheLRoute) {
    for (std::uint64_t seed : {1, 2}) {
        const trial::TrialResult r = walk(seed, true);
        EXPECT_TRUE(r.reached) << "walker " << seed << " ended " << r.ended << " " << r.end_distance_m
                               << " m from the end";
        EXPECT_EQ(r.wrong_cues, 0) << "walker " << seed;
        // Not yet held here: the lateral bar (p95 0.6 m) and no collision. Walkers who turn
        // early or late at the corner brush its walls (issue 32's note has the figures).
        std::cerr << "walker " << seed << ": " << r.ended << " in " << r.seconds << " s, lateral p95 "
                  << r.lateral_p95_m << " m, " << r.collisions.size() << " collisions, " << r.cues.size()
                  << " cues\n";
        int turns = 0;
        for (const trial::TrialCue& c : r.cues)
            turns += c.kind == "turn";
        EXPECT_GT(turns, 0) << "walker " << seed << " arrived without being guided";
    }
}

TEST_F(ClosedLoop, WithoutGuidanceTheWalkerDoesNotArrive) {
    const trial::TrialResult r = walk(1, false);
    EXPECT_FALSE(r.reached);
    EXPECT_GT(r.end_distance_m, 1.0);
}

}  // namespace
}  // namespace blindnav
