#include "core/sim/scene_spec.hpp"

#include <fstream>

#include <gtest/gtest.h>

#include "core/common/error.hpp"
#include "core/sim/simulation.hpp"
#include "tests/support/test_support.hpp"

namespace blindnav::sim {
namespace {

TEST(SceneSpec, ReadsJsonAndYamlAlike) {
    test::TempDir dir;
    std::ofstream(dir.file("s.json")) << R"({"name": "hall", "route": [[0,0],[0,5],[3,5]], "kind": "indoor",
        "corridor_width": 2.2, "eye_height": 1.7, "seed": 9,
        "surfaces": [{"origin": [0,0,3], "u": [1,0,0], "v": [0,1,0], "width": 0.5, "height": 1, "material": "brick"}],
        "obstacles": [{"position": [0, 3], "class": "person", "width": 0.6, "height": 1.7, "facing": [0, -1]}],
        "walker": {"navigate_speed": 1.1, "start_offset": [0.1, 0], "excursions": [{"start_m": 2, "duration_s": 2.5, "offset_m": 0.85}]}})";
    std::ofstream(dir.file("s.yaml"))
        << "name: hall\nroute: [[0,0],[0,5],[3,5]]\nkind: indoor\ncorridor_width: 2.2\n"
           "eye_height: 1.7\nseed: 9\nsurfaces:\n  - {origin: [0,0,3], u: [1,0,0], v: [0,1,0], "
           "width: 0.5, height: 1, material: brick}\nobstacles:\n  - {position: [0, 3], "
           "class: person, width: 0.6, height: 1.7, facing: [0, -1]}\nwalker:\n  "
           "navigate_speed: 1.1\n  start_offset: [0.1, 0]\n  excursions:\n    - {start_m: 2, "
           "duration_s: 2.5, offset_m: 0.85}\n";
    for (const char* name : {"s.json", "s.yaml"}) {
        const SceneSpec s = load_scene_spec(dir.file(name));
        EXPECT_EQ(s.name, "hall") << name;
        ASSERT_EQ(s.route.size(), 3u);
        EXPECT_TRUE(s.route[2].isApprox(Eigen::Vector2d(3, 5)));
        EXPECT_DOUBLE_EQ(s.corridor_width, 2.2);
        EXPECT_DOUBLE_EQ(s.eye_height, 1.7);
        EXPECT_EQ(s.seed, 9u);
        ASSERT_EQ(s.extra_surfaces.size(), 1u);
        EXPECT_EQ(s.extra_surfaces[0].material, Material::brick);
        ASSERT_TRUE(s.obstacles.has_value());
        EXPECT_EQ((*s.obstacles)[0].label, "person");
        ASSERT_TRUE(s.walker.excursions.has_value());
        EXPECT_DOUBLE_EQ((*s.walker.excursions)[0].offset, 0.85);
        EXPECT_DOUBLE_EQ(*s.walker.navigate_speed, 1.1);
    }
    // And it runs: the scene's walker follows its file.
    Simulation sim(load_scene_spec(dir.file("s.yaml")), {}, PhotoLibrary{});
    EXPECT_DOUBLE_EQ(sim.plan(Pass::navigate).style.speed, 1.1);
    EXPECT_EQ(sim.obstacles().size(), 1u);
}

TEST(SceneSpec, AClosedRouteCanBeWalkedPastItsStart) {
    test::TempDir dir;
    std::ofstream(dir.file("loop.json"))
        << R"({"route": [[0,0],[0,4],[-4,4],[-4,0],[0,0]], "walker": {"past_start_m": 2.5}})";
    const SceneSpec spec = load_scene_spec(dir.file("loop.json"));
    EXPECT_DOUBLE_EQ(spec.walker.past_start_m, 2.5);
    SceneSpec plain = spec;
    plain.walker.past_start_m = 0;
    const Simulation past(spec, {}, PhotoLibrary{}), at(plain, {}, PhotoLibrary{});
    // The walk is 2.5 m longer, less what rounding the corner at the start saves, and ends on the
    // first leg, 2.5 m from the start.
    const double longer = past.recorded_path().length() - at.recorded_path().length();
    EXPECT_GT(longer, 2.0);
    EXPECT_LT(longer, 2.5);
    const Eigen::Vector2d end = past.recorded_path().points().back();
    EXPECT_NEAR(end.x(), 0.0, 0.15);
    EXPECT_NEAR(end.y(), 2.5, 0.15);
}

TEST(SceneSpec, BadFieldsAreNamed) {
    test::TempDir dir;
    auto expect_error = [&](const std::string& text, const std::string& needle) {
        std::ofstream(dir.file("bad.json")) << text;
        try {
            load_scene_spec(dir.file("bad.json"));
            FAIL() << "accepted " << text;
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
            EXPECT_NE(std::string(e.what()).find("bad.json"), std::string::npos) << e.what();
        }
    };
    expect_error(R"({"route": [[0,0]]})", "route");
    expect_error(R"({"route": [[0,0],[0,"a"]]})", "route");
    expect_error(R"({"route": [[0,0],[0,5]], "corridor_width": -1})", "corridor_width");
    expect_error(R"({"route": [[0,0],[0,5]], "kind": "underwater"})", "kind");
    expect_error(R"({"route": [[0,0],[0,5]], "surfaces": [{"origin": [0,0], "u": [1,0,0], "v": [0,1,0]}]})",
                 "surfaces[0].origin");
    expect_error(R"({"route": [[0,0],[0,5]], "surfaces": [{"origin": [0,0,0], "u": [1,0,0], "v": [1,1,0]}]})",
                 "perpendicular");
    expect_error(R"({"route": [[0,0],[0,5]], "walker": {"excursions": [{"duration_s": 2}]}})", "start_m");
    expect_error(R"({"route": [[0,0],[0,5]], "walker": {"past_start_m": -1}})", "past_start_m");
    expect_error(R"({"route": [[0,0],[0,5]],)", "not valid JSON");
    EXPECT_THROW(load_scene_spec(dir.file("missing.json")), Error);
}

}  // namespace
}  // namespace blindnav::sim
