#pragma once
// Turns a successful two-view initialization into the first two keyframes and their points,
// refines them by a full bundle adjustment and fixes the scale: median scene depth 1 in the first
// keyframe.

#include <optional>
#include <string>

#include "core/data/map.hpp"
#include "core/slam/frame.hpp"
#include "core/slam/slam_context.hpp"
#include "core/solve/two_view_initializer.hpp"

namespace blindnav::slam {

struct InitialMap {
    data::KeyframeId first = data::kNone, second = data::kNone;
};

// Starts map segment `segment` (the whole map when it is the first; Keyframe::segment): its first
// keyframe is the segment's origin. On failure (too few points survive) nothing of it is left in
// the map and `reason` says why; other segments are never touched.
std::optional<InitialMap> create_initial_map(const SlamContext& context, data::Map& map, const Frame& first,
                                             const Frame& second, const solve::TwoViewResult& two_view,
                                             int segment, std::string* reason);

}  // namespace blindnav::slam
