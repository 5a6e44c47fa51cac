#pragma once
// Map merging in record mode. When tracking is lost for good, the recording goes on in a new map
// segment with its own coordinates and scale (Tracker). Each keyframe the new segment maps is
// looked for in the earlier segments (descriptor matching, PnP on their points: the
// relocalization that tracking uses, then their local map); when found, the keyframe is posed in
// both segments, and the depths both give its features fix the scale between them. Merging carries the new
// segment into the earlier one's coordinates and fuses the shared points; the recorder's final
// global adjustment then refines the joined map. ORB-SLAM3's atlas does the same with a
// vocabulary; a route's few segments are searched by brute force here.

#include <optional>
#include <set>
#include <vector>

#include "core/common/sim3.hpp"
#include "core/data/map.hpp"
#include "core/slam/slam_context.hpp"

namespace blindnav::slam {

struct MapMergingOptions {
    int min_inliers = 30;        // PnP inliers of the relocalization
    int min_local_inliers = 50;  // points of the found place's local map, as relocalized
    // The scale: a pair's depth ratio agrees with the median ratio within this share; at least
    // this many pairs, and this share of them, agree. The pose is already established by then (PnP
    // and the local map); a young segment's keyframe has few points of its own to pair (47-53 on
    // a foreign walk after a 4 s blackout, 29-31 agreeing).
    double depth_ratio_tolerance = 0.2;
    int min_agreeing_pairs = 20;
    double min_agreeing_share = 0.5;
    int recent_candidates = 3;    // newest keyframes of each other segment, every time
    int rotating_candidates = 2;  // plus this many older ones, in turn
};

struct MergeCandidate {
    data::KeyframeId current = data::kNone, found = data::kNone;
    int from_segment = 0, into_segment = 0;
    Sim3 correction;                                             // current's segment -> found's segment
    std::vector<std::pair<data::PointId, data::PointId>> fused;  // (current's point, found's point)
};

class MapMerger {
  public:
    MapMerger(const SlamContext& context, data::Map& map, MapMergingOptions options = {});

    // Looks for `current`'s view in the other segments but `ignored` (abandoned ones). Takes the
    // map lock.
    std::optional<MergeCandidate> detect(data::KeyframeId current, const std::set<int>& ignored);
    // Carries the current segment into the found one (Map::merge_segment) and fuses the shared
    // points; false when either keyframe was culled or merged meanwhile. Takes the map lock; the
    // caller keeps tracking paused and moves what it holds in the old coordinates
    // (Tracker::segment_merged).
    bool merge(const MergeCandidate& candidate);

  private:
    std::vector<data::KeyframeId> candidates(int current_segment, const std::set<int>& ignored);

    const SlamContext& ctx_;
    data::Map& map_;
    MapMergingOptions options_;
    std::size_t turn_ = 0;  // which older keyframes are tried next
};

}  // namespace blindnav::slam
