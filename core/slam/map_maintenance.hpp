#pragma once
// Bundle adjustment over the map's keyframes and points, written back with outlier observations
// removed. Used at initialization (global) and by local mapping (local).

#include <optional>
#include <set>
#include <vector>

#include "core/data/map.hpp"
#include "core/optimize/bundle_adjuster.hpp"
#include "core/slam/slam_context.hpp"

namespace blindnav::slam {

// Optimizes keyframes `active` and every point they observe; other keyframes observing those points
// are held fixed, and so is `gauge` (the first keyframe fixes the map's frame). In three steps, so
// that the solve (the slow part) runs without the map's lock while tracking goes on: prepare and
// apply under the lock, solve outside it. apply skips keyframes and points culled in between.
struct PreparedBundle {
    optimize::BaProblem problem;
    std::vector<data::KeyframeId> cameras;
    std::vector<data::PointId> points;
};
// `extra_points` join the points the active keyframes see, with their observations (the keyframes
// that see them held fixed unless active): the floor mapped beneath a window, for its eye height.
PreparedBundle prepare_bundle(const SlamContext& context, const data::Map& map,
                              const std::set<data::KeyframeId>& active, data::KeyframeId gauge,
                              const std::vector<data::PointId>& extra_points = {});
// `options.stop`, when given, cuts the solve short (see optimize::BaOptions); false when there is
// nothing to solve or the solver failed.
bool solve_bundle(const SlamContext& context, PreparedBundle& bundle, const optimize::BaOptions& options);
// Writes the solution back and removes the outlier observations; returns how many it removed.
int apply_bundle(const SlamContext& context, data::Map& map, const PreparedBundle& bundle);

// Every keyframe of the route (of one segment when `segment` >= 0) and every point they see, the
// first keyframe fixed; nothing when there is no keyframe. Applying also refreshes every keyframe's
// covisibility.
std::optional<PreparedBundle> prepare_global_bundle(const SlamContext& context, const data::Map& map,
                                                    int segment = -1);
void apply_global_bundle(const SlamContext& context, data::Map& map, const PreparedBundle& bundle);
void global_bundle_adjustment(const SlamContext& context, data::Map& map, int iterations, int segment = -1);

}  // namespace blindnav::slam
