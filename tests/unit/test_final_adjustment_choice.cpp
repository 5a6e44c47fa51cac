// The final adjustment's choice between its two solutions (slam/final_adjustment.hpp).

#include <gtest/gtest.h>

#include "core/slam/final_adjustment.hpp"

namespace blindnav::slam {
namespace {

FinalAdjustment spreads(std::optional<double> at_default, std::optional<double> at_candidate) {
    FinalAdjustment f;
    f.spread_default = at_default;
    f.spread_candidate = at_candidate;
    return f;
}

TEST(FinalAdjustmentChoice, TheCandidateIsKeptUnlessTheDefaultIsClearlyMoreLevel) {
    EXPECT_TRUE(prefers_candidate(spreads(0.010, 0.005), 1.5));     // more level
    EXPECT_TRUE(prefers_candidate(spreads(0.0088, 0.0105), 1.5));   // square seed 2's 58 keyframes
    EXPECT_FALSE(prefers_candidate(spreads(0.0076, 0.0165), 1.5));  // KITTI 07's tight weights
    EXPECT_FALSE(prefers_candidate(spreads(0.010, 0.016), 1.5));    // beyond the margin: the default
    // Margin 1: whichever is more level.
    EXPECT_FALSE(prefers_candidate(spreads(0.0088, 0.0105), 1.0));
    EXPECT_TRUE(prefers_candidate(spreads(0.0105, 0.0088), 1.0));
}

TEST(FinalAdjustmentChoice, AFloorMeasuredUnderOneSolutionOnlyKeepsTheDefault) {
    EXPECT_FALSE(prefers_candidate(spreads(std::nullopt, 0.001), 1.5));
    EXPECT_FALSE(prefers_candidate(spreads(0.02, std::nullopt), 1.5));
    EXPECT_FALSE(prefers_candidate(spreads(std::nullopt, std::nullopt), 10));
}

}  // namespace
}  // namespace blindnav::slam
