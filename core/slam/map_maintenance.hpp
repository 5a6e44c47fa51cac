#pragma once
// Bundle adjustment over the map's keyframes and points, written back with outlier observations
// removed. Used at initialization (global) and by local mapping (local).

#include <set>

#include "core/data/map.hpp"
#include "core/slam/slam_context.hpp"

namespace blindnav::slam {

// Optimizes keyframes `active` and every point they observe; other keyframes observing those points
// are held fixed, and so is `gauge` (the first keyframe fixes the map's frame). Returns the number
// of outlier observations removed.
int bundle_adjust_keyframes(const SlamContext& context, data::Map& map, const std::set<data::KeyframeId>& active,
                            data::KeyframeId gauge, int iterations);

void global_bundle_adjustment(const SlamContext& context, data::Map& map, int iterations);

}  // namespace blindnav::slam
