#pragma once
// The global bundle adjustment that ends a recording, with the weight of aligned observations
// chosen per map by the floor.
//
// Why: the weight of aligned observations (SlamContext::aligned_sigma) pulls the two data sets
// with exact or surveyed truth opposite ways (issue 4's notes since 2026-12-18). On the synthetic
// walks, tight weights (0.2; 0.05 since 2026-12-22) take most drift out of the turns; on KITTI 07
// they cost 0.28 -> 0.35 m.
// No statistic of the map's own residuals told the two apart, because the map bends to fit its
// observations. The floor is outside that loop: a walker's eye (or a car's camera) stays at one
// height above it, so a map whose scale drifts shows the camera's height over the floor changing
// along the route (guidance::FloorFit::height_spread). Measured on the final adjustment alone
// (2026-12-21): tight weights lower that spread on 9 of 9 synthetic runs (U, square, L seeds 1-3)
// and raise it on KITTI 07 (0.76 -> 1.65 %), the same way they move each one's error against the
// truth. So both weights are solved and the map keeps the one under which the floor stays level.

#include <optional>

#include "core/data/map.hpp"
#include "core/slam/eye_height.hpp"
#include "core/slam/slam_context.hpp"

namespace blindnav::slam {

struct FinalAdjustment {
    double aligned_sigma = 1.0;  // the weight the map was adjusted with
    // Floor height spread (share of the height) under each solution; nullopt where the floor could
    // not be measured, or where no choice was made. Then the map keeps context.aligned_sigma.
    std::optional<double> spread_default, spread_candidate;
    double seconds = 0;         // wall time, both solves and the choice
    EyeHeightTerms eye_height;  // what held the solution's scale to the floor (none when off)
};

struct FinalAdjustmentOptions {
    // At most; a solve stops sooner once converged. The default weight converges in about 9; the
    // stiff candidate (aligned observations at 0.05, many in the Huber kernel's linear part) only
    // slowly, 44-47 on U seed 1 and the 810-frame route, and the last iterations move the map's
    // scale drift, not its cost. U seed 1 under grey jitter 8, sequential: 0.226 % off the truth
    // at 20, 0.109 at 25, 0.057 at 30, 0.056 at 50 (an adjustment started from the truth with the
    // same weights: 0.13 %). Five routes x seeds 1-6 at 50: mean 0.0666 -> 0.0665 %, and U seed
    // 1's other seven jitters unchanged. 50 cost the 810-frame route about 3 s (finishing 6 -> 9 s
    // after the walk, 27 s of video recorded in 26-27 s as fast, at the bar); 30 about 1-1.5 s
    // (2026-12-22, fifth session).
    int iterations = 30;
    // Aligned observations' sigma of the second solve; 0 (or context.aligned_sigma) solves once.
    double candidate_sigma = 0;
    // The default solution is kept only when the candidate's floor drifts more than this many
    // times the default's (RecorderOptions::final_candidate_margin says why); 1 = the more level.
    double default_margin = 1;
    // The keyframes and points of this map segment only, its first keyframe fixed (a recording whose
    // parts never met adjusts each in its own coordinates); -1: the whole map.
    int segment = -1;
    // Each keyframe held at one shared height over the floor beneath it, at this sigma (a share of
    // the height; eye_height.hpp); 0: reprojections only.
    // With it, the candidate solve starts from the default one's solution rather than from the
    // map as it was. Why (2026-12-24): the default solve takes a jump of the scale out of the map
    // (square seed 4 of the realistic preset: 3.95 -> 0.80 % off the truth), but the candidate's
    // stiff aligned observations (sigma 0.05) held the map where it started, and the floor (whose
    // measure does not see a jump of more than 25 %) chose the candidate: 3.93 %.
    double eye_height_sigma = 0;
};

// Adjusts every keyframe and point (the first keyframe fixed), once with context.aligned_sigma and,
// when asked, once with the candidate sigma; applies the candidate unless the default's floor
// stays more level by `default_margin`, and the default one when the floor cannot judge both.
// Returns what was chosen. The two solves run one after the other, and only the first one's
// solution and outliers are kept during the second: at the end of the 810-frame route each
// solve's observations are about 9 MB (143,000 of 64 bytes), and this adjustment is the peak of
// the recording's memory.
FinalAdjustment final_bundle_adjustment(const SlamContext& context, data::Map& map,
                                        const FinalAdjustmentOptions& options);

// The choice itself: the candidate's solution when the floor was measured under both and the
// candidate's spread is under `default_margin` times the default's.
bool prefers_candidate(const FinalAdjustment& spreads, double default_margin);

}  // namespace blindnav::slam
