// The closed-loop walker (core/trial): it understands every phrase the cue policy says, in each
// direction style, and moves as a person would: veering a few metres over 25 m without guidance,
// turning by what was said within its error, turning where "In N metres" said.

#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "core/guidance/cue_policy.hpp"
#include "core/trial/blind_walker.hpp"
#include "core/trial/cue_understanding.hpp"

namespace blindnav::trial {
namespace {

guidance::Cue cue(const std::string& text, double pan = 0) {
    guidance::Cue c;
    c.text = text;
    c.pan = pan;
    return c;
}

double degrees_between(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return std::remainder(std::atan2(b.y(), b.x()) - std::atan2(a.y(), a.x()), 2 * std::numbers::pi) * 180 /
           std::numbers::pi;
}

TEST(CueUnderstanding, EveryTurnThePolicySaysInEachStyle) {
    using guidance::DirectionWords;
    // Turns are said from 20 degrees on (GuideOptions::straight_deg; the turn said ahead is a
    // corner of the route, sharper still).
    for (double angle = -175; angle <= 175; angle += 5) {
        if (std::abs(angle) < 20)
            continue;
        for (const bool slight : {false, true}) {
            for (const DirectionWords style :
                 {DirectionWords::words, DirectionWords::clock, DirectionWords::degrees}) {
                // As the policy says it: capitalised, alone or after "In N metres, ".
                std::string said = guidance::say_turn(angle, style, slight);
                said[0] = static_cast<char>(std::toupper(said[0]));
                const Instruction now = understand(cue(said, angle > 0 ? 1 : -1));
                ASSERT_EQ(now.action, Instruction::Action::turn) << said;
                const bool around =
                    said.find("around") != std::string::npos || said.find(" 6 o'clock") != std::string::npos;
                if (!around) {
                    EXPECT_EQ(now.angle_deg > 0, angle > 0) << said;
                } else {
                    EXPECT_EQ(std::abs(now.angle_deg), 180.0) << said;
                }
                if (style == DirectionWords::clock) {
                    EXPECT_LE(std::abs(std::remainder(now.angle_deg - angle, 360.0)), 15.0) << said;
                } else if (style == DirectionWords::degrees && !around) {
                    EXPECT_NEAR(now.angle_deg, angle, 5.0) << said;
                } else if (style == DirectionWords::words && !around) {
                    EXPECT_EQ(std::abs(now.angle_deg), slight ? 30.0 : 90.0) << said;
                }
                const Instruction ahead =
                    understand(cue("In 3 metres, " + guidance::say_turn(angle, style, slight)));
                EXPECT_EQ(ahead.action, Instruction::Action::turn_ahead) << said;
                EXPECT_EQ(ahead.distance_m, 3.0);
            }
        }
    }
}

TEST(CueUnderstanding, TheOtherPhrasesOfThePolicy) {
    using A = Instruction::Action;
    EXPECT_EQ(understand(cue("Off route, go left", -1)).action, A::go_side);
    EXPECT_EQ(understand(cue("Off route, go left", -1)).side, -1);
    EXPECT_EQ(understand(cue("Off route, go right", 1)).side, 1);
    EXPECT_EQ(understand(cue("Back on route")).action, A::back_on_route);
    EXPECT_EQ(understand(cue("You have arrived")).action, A::arrived);
    EXPECT_EQ(understand(cue("Position lost. Stop and wait.")).action, A::stop);
    EXPECT_FALSE(understand(cue("Position lost. Stop and wait.")).turn_slowly);
    EXPECT_TRUE(understand(cue("Position lost. Stop and turn slowly.")).turn_slowly);
    const Instruction search = understand(cue("Still lost. Turn slowly right", 1));
    EXPECT_EQ(search.action, A::stop);
    EXPECT_TRUE(search.turn_slowly);
    EXPECT_EQ(search.side, 1);
    EXPECT_EQ(understand(cue("Still lost. Turn slowly left", -1)).side, -1);
    EXPECT_EQ(understand(cue("Finding position. Wait.")).action, A::stop);
    EXPECT_EQ(understand(cue("Position found")).action, A::resume);
    EXPECT_EQ(understand(cue("Next part of the route found")).action, A::resume);
    const Instruction obstacle = understand(cue("person ahead, 2 metres"));
    EXPECT_EQ(obstacle.action, A::obstacle);
    EXPECT_EQ(obstacle.distance_m, 2.0);
    EXPECT_EQ(understand(cue("bicycle ahead, 1 metre")).distance_m, 1.0);
    // Nothing to do: progress, and a gap of the route (walked on with help, or straight on).
    EXPECT_EQ(understand(cue("12 metres to go")).action, A::none);
    EXPECT_EQ(understand(cue("The route has a gap here. Guidance pauses until the next part.")).action,
              A::none);
    EXPECT_EQ(understand(cue("Gap in the route. Guidance paused.")).action, A::none);
}

TEST(BlindWalker, VeersAFewMetresOverTwentyFiveWithoutGuidance) {
    // Published veering of blind walkers trying to walk straight: a few metres off over 20-30 m.
    std::vector<double> off;
    for (std::uint64_t seed = 1; seed <= 60; ++seed) {
        BlindWalker w(WalkerTraits::random(seed), {0, 0}, {0, 1}, 1.6, seed);
        double t = 0;
        while (w.walked_m() < 25 && t < 60)
            w.advance_to(t += 0.1);
        off.push_back(w.position().x());
    }
    double sum2 = 0;
    for (double x : off)
        sum2 += x * x;
    const double rms = std::sqrt(sum2 / static_cast<double>(off.size()));
    EXPECT_GT(rms, 1.0);
    EXPECT_LT(rms, 5.0);
}

TEST(BlindWalker, TurnsByWhatWasSaidWithinItsError) {
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
        WalkerTraits traits = WalkerTraits::random(seed);
        traits.veer_bias_deg_per_m = traits.veer_deg_per_sqrt_m = 0;  // the turn alone
        BlindWalker w(traits, {0, 0}, {0, 1}, 1.6, seed);
        w.advance_to(2.0);
        const Eigen::Vector2d before = w.heading();
        Instruction turn;
        turn.action = Instruction::Action::turn;
        turn.angle_deg = 90;
        w.hear(turn, 2.0);
        w.advance_to(2.0 + traits.reaction_s - 0.05);
        EXPECT_NEAR(degrees_between(before, w.heading()), 0.0, 1e-9) << "acted before its reaction time";
        w.advance_to(8.0);
        EXPECT_NEAR(degrees_between(before, w.heading()), 90.0, 90.0 * traits.turn_error + 1e-6);
        EXPECT_GT(std::abs(degrees_between(before, w.heading()) - 90.0), 0.0);
    }
}

TEST(BlindWalker, TurnsWhereInNMetresSaid) {
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
        WalkerTraits traits = WalkerTraits::random(seed);
        traits.veer_bias_deg_per_m = traits.veer_deg_per_sqrt_m = 0;
        BlindWalker w(traits, {0, 0}, {0, 1}, 1.6, seed);
        double t = 2.0;
        w.advance_to(t);
        const double said_at = w.walked_m();
        w.hear(understand(cue("In 4 metres, turn right", 0.5)), t);
        double turned_at = -1;
        while (t < 20 && turned_at < 0) {
            w.advance_to(t += 1.0 / 30);
            if (std::abs(degrees_between({0, 1}, w.heading())) > 1)
                turned_at = w.walked_m() - said_at;
        }
        EXPECT_GE(turned_at, 4 * (1 - traits.ahead_error) - 0.05);
        EXPECT_LE(turned_at, 4 * (1 + traits.ahead_error) + 0.05);
    }
}

}  // namespace
}  // namespace blindnav::trial
