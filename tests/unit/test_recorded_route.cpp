// The shared route maps (tests/support/recorded_route.hpp): what one test program stores, another
// reads back bit for bit, alignment included; a forgotten map is gone.
#include <cstdlib>
#include <filesystem>
#include <random>

#include <gtest/gtest.h>

#include "core/mapfile/map_file.hpp"
#include "tests/support/map_fixture.hpp"
#include "tests/support/recorded_route.hpp"
#include "tests/support/test_support.hpp"

namespace blindnav {
namespace {

TEST(RecordedRoute, AStoredMapAndItsAlignmentComeBackExactly) {
    test::TempDir dir;
    ASSERT_EQ(setenv("BLINDNAV_ROUTE_MAPS", dir.path().c_str(), 1), 0);
    data::Map map;
    test::build_fixture_map(map);
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-3, 3);
    Sim3 alignment;
    alignment.scale = 1 + std::abs(u(rng));
    alignment.rotation =
        Eigen::AngleAxisd(u(rng), Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized()).toRotationMatrix();
    alignment.translation = Eigen::Vector3d(u(rng), u(rng), u(rng));
    const test::RecordedRoute stored = test::encode_recorded_route(test::fixture_settings(), map, alignment);
    test::store_recorded_route("straight", stored);

    // A stored map is read back, never recorded: this simulation is not rendered.
    const sim::PhotoLibrary no_photos;
    sim::Simulation simulation(test::route_scene("straight"), {}, no_photos);
    const test::RecordedRoute read = test::recorded_route("straight", simulation);
    EXPECT_EQ(read.map_file, stored.map_file);
    EXPECT_EQ(read.map_to_world.scale, alignment.scale);
    EXPECT_EQ(read.map_to_world.rotation, alignment.rotation);
    EXPECT_EQ(read.map_to_world.translation, alignment.translation);
    const mapfile::RouteMap decoded = mapfile::decode(read.map_file.data(), read.map_file.size(), "stored");
    EXPECT_EQ(decoded.map->keyframes_in_order(), map.keyframes_in_order());

    test::forget_recorded_route("straight");
    EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
    unsetenv("BLINDNAV_ROUTE_MAPS");
}

}  // namespace
}  // namespace blindnav
