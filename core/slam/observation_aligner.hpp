#pragma once
// Keyframe observations aligned to an earlier view of their point. A FAST corner found again in a
// later keyframe sits about a pixel from where the same texture lay before, and those errors are
// correlated along a point's track and across a frame: a bundle adjustment started from the true
// map drifts as far as the recorded one on the turning routes (issue 4's notes of 2026-12-17).
// Each new observation is moved to where its patch matches the patch of the point's most alike
// earlier view (the first view, or one aligned already), warped by the relative pose at the
// point's depth; see match::align_patch. The patches are the images as read: a distorted lens and
// a rolling shutter's rows are taken into account both ways (SlamContext::image).
//
// Views are kept as image pyramids for the last `window` keyframes only (about 1 MB each at
// 640x480), then released: views older than that are not used as references.

#include <cstddef>
#include <limits>
#include <set>
#include <utility>
#include <vector>

#include "core/data/map.hpp"
#include "core/slam/slam_context.hpp"

namespace blindnav::slam {

class ObservationAligner {
  public:
    ObservationAligner(const SlamContext& context, std::size_t window = 20);

    // Aligns the observations of `keyframes` not tried before; `current` is the newest keyframe.
    // Releases the pyramids of keyframes that left the window. The caller holds the map lock.
    void align(data::Map& map, data::KeyframeId current, const std::vector<data::KeyframeId>& keyframes);
    // Releases every pyramid (the recording is over).
    void release_all(data::Map& map) { release_old(map, std::numeric_limits<data::KeyframeId>::max()); }

  private:
    void align_keyframe(data::Map& map, data::Keyframe& kf, data::KeyframeId oldest);
    void release_old(data::Map& map, data::KeyframeId oldest);

    const SlamContext& ctx_;
    std::size_t window_;
    std::set<std::pair<data::KeyframeId, std::size_t>> tried_;  // (keyframe, feature)
    std::set<std::pair<data::KeyframeId, std::size_t>> aligned_;
};

}  // namespace blindnav::slam
