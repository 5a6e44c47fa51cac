// Vibration patterns on in-process lines: timing, priority, and that no motor can stay on.
#include <gtest/gtest.h>

#include <thread>

#include "drivers/haptics/haptic_player.hpp"
#include "drivers/haptics/output_lines.hpp"

namespace blindnav::drivers {
namespace {

using namespace std::chrono_literals;

double seconds(std::chrono::steady_clock::duration d) {
    return std::chrono::duration<double>(d).count();
}

TEST(Haptics, KnownPatternsAreBoundedAndSided) {
    for (const char* id : {"short", "long", "triple", "both_fast", "both_long", "left_single", "right_double",
                           "left_long", "right_long", "left_double", "right_single"}) {
        const auto p = haptic_pattern(id);
        ASSERT_TRUE(p) << id;
        double total = 0;
        for (const auto& s : *p) {
            EXPECT_GT(s.on_s, 0) << id;
            EXPECT_LE(s.on_s, 0.5) << id;
            total += s.on_s + s.off_s;
            if (std::string(id).rfind("left", 0) == 0) {
                EXPECT_EQ(s.mask, 1u) << id;
            }
            if (std::string(id).rfind("right", 0) == 0) {
                EXPECT_EQ(s.mask, 2u) << id;
            }
        }
        EXPECT_LT(total, 1.5) << id;  // a cue's vibration is short
    }
    EXPECT_FALSE(haptic_pattern("none"));
    EXPECT_FALSE(haptic_pattern("nonsense"));
}

TEST(Haptics, PlaysAPatternWithItsTiming) {
    InProcessLines lines(2);
    {
        HapticPlayer player(lines);
        player.play(*haptic_pattern("left_double"), 4);
        std::this_thread::sleep_for(600ms);
    }
    const auto c = lines.changes();
    ASSERT_EQ(c.size(), 4u);  // on, off, on, off of the left motor only
    for (std::size_t i = 0; i < c.size(); ++i) {
        EXPECT_EQ(c[i].line, 0u);
        EXPECT_EQ(c[i].on, i % 2 == 0);
    }
    EXPECT_NEAR(seconds(c[1].when - c[0].when), 0.12, 0.04);
    EXPECT_NEAR(seconds(c[2].when - c[1].when), 0.10, 0.04);
}

TEST(Haptics, NoLineStaysOnBeyondTheLimit) {
    InProcessLines lines(2);
    {
        HapticPlayer player(lines, {.max_on_s = 0.2, .tick_s = 0.005});
        player.play({{3, 10.0, 0.0}}, 0);  // a pattern that asks for ten seconds
        std::this_thread::sleep_for(400ms);
        EXPECT_FALSE(lines.is_on(0));
        EXPECT_FALSE(lines.is_on(1));
        player.play({{3, 10.0, 0.0}}, 0);
        std::this_thread::sleep_for(50ms);
        EXPECT_TRUE(lines.is_on(0));
    }  // destroyed while on
    EXPECT_FALSE(lines.is_on(0));
    EXPECT_FALSE(lines.is_on(1));
    const auto c = lines.changes();
    for (std::size_t i = 0; i + 1 < c.size(); ++i) {
        if (c[i].on && c[i].line == 0) {
            EXPECT_LE(seconds(c[i + 1].when - c[i].when), 0.25);
        }
    }
}

TEST(Haptics, UrgentCutsAndLessUrgentWaitsItsTurnOrIsDropped) {
    InProcessLines lines(2);
    HapticPlayer player(lines);
    player.play(*haptic_pattern("left_long"), 4);
    std::this_thread::sleep_for(50ms);
    player.play(*haptic_pattern("right_single"), 6);  // less urgent while playing: dropped
    std::this_thread::sleep_for(20ms);
    EXPECT_TRUE(lines.is_on(0));
    EXPECT_FALSE(lines.is_on(1));
    player.play(*haptic_pattern("both_fast"), 0);  // obstacle: cuts in
    std::this_thread::sleep_for(30ms);
    EXPECT_TRUE(lines.is_on(0));
    EXPECT_TRUE(lines.is_on(1));
    std::this_thread::sleep_for(700ms);
    EXPECT_FALSE(lines.is_on(0));
    EXPECT_FALSE(lines.is_on(1));
}

}  // namespace
}  // namespace blindnav::drivers
