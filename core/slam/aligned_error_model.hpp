#pragma once
// How the map's aligned observations (ObservationAligner) sit against the map itself: their size,
// and how alike a point's consecutive ones are. A diagnostic of the images a map was made from,
// printed by `blindnav record` and reported by `blindnav eval routes`.
//
// Issue 4's fourth note of 2026-12-18: on KITTI 07 the map's drift comes from real tracks' errors
// along their own image motion, which run alike from one view to the next. Against points
// triangulated from the true poses, the aligned errors' RMS is 0.77 level sigmas with a lag-1
// correlation of 0.74 / 0.62 (x / y); on the synthetic U route (seed 2) 0.24 and 0.27 / 0.36.
// Against the map, which bends towards them, the difference shrinks: KITTI 0.35 and 0.58, U seed 2
// 0.20 and 0.41, L seed 1 0.22 and 0.53 (default sigma). Setting the aligned sigma from these
// figures (RMS inflated by sqrt((1 + rho) / (1 - rho)), a few rounds of the final adjustment) was
// tried and is not used: on KITTI the sigma runs down each round (0.70 0.53 0.43 0.35) and the ATE
// goes 0.283 -> 0.342 m.

#include "core/data/map.hpp"
#include "core/slam/slam_context.hpp"

namespace blindnav::slam {

struct AlignedErrorStats {
    int observations = 0;         // aligned observations counted (within the adjustment's gate)
    int pairs = 0;                // consecutive aligned observations of a point, both counted
    double rms = 0;               // per axis, in their level's sigmas
    double lag1_correlation = 0;  // between a point's consecutive aligned errors, pooled over axes
};

// Residuals of the aligned observations against the map's points and keyframes, those within the
// chi-square gate at context.aligned_sigma; each point's observations taken in keyframe order.
AlignedErrorStats measure_aligned_errors(const SlamContext& context, const data::Map& map);

}  // namespace blindnav::slam
