#pragma once
// Local mapping, run on each new keyframe: link its points, cull recently created points that do
// not hold up, triangulate new points with its covisible keyframes, run a local bundle adjustment
// and cull keyframes whose points other keyframes already see.

#include <atomic>
#include <deque>
#include <vector>

#include "core/data/map.hpp"
#include "core/slam/local_eye_height.hpp"
#include "core/slam/map_maintenance.hpp"
#include "core/slam/observation_aligner.hpp"
#include "core/slam/slam_context.hpp"

namespace blindnav::slam {

struct LocalMapperStats {
    int keyframes_processed = 0;
    int points_created = 0;
    int points_culled = 0;
    int keyframes_culled = 0;
    int bundles_skipped = 0;         // a keyframe was already waiting
    int bundles_interrupted = 0;     // cut short because the tracker wanted a keyframe
    int bundles_held_to_height = 0;  // with eye-height terms (LocalEyeHeight)
    double triangulate_ms = 0, fuse_ms = 0, bundle_ms = 0, cull_ms = 0;  // totals
};

class LocalMapper {
  public:
    // With `align_observations`, keyframe observations are aligned to earlier views before each
    // local adjustment (keyframes must carry their pyramids; see ObservationAligner).
    // With `eye_height` on, local adjustments hold the keyframes at the route's eye height.
    LocalMapper(const SlamContext& context, data::Map& map, bool align_observations = false,
                const LocalEyeHeightOptions& eye_height = {.sigma = 0});

    // Processes one keyframe (takes the map lock while it works, but not during the local bundle
    // adjustment's solve, so that tracking goes on beside it).
    void process(data::KeyframeId keyframe);
    // Called from the tracking thread when it wants a keyframe while mapping is busy: the running
    // adjustment stops after its current iteration (and is skipped if it has not started), as
    // ORB-SLAM does. Cleared when the next keyframe's processing starts.
    void interrupt() { interrupt_.store(true); }
    // True while the local adjustment's solve runs (without the map lock): a keyframe made now is
    // mapped as soon as the solve has stopped, after its current iteration.
    bool adjusting() const { return adjusting_.load(); }
    // How long the last keyframe's processing held the map (all but the adjustment's solve), in ms:
    // about what tracking waits for when mapping takes the next one.
    double last_locked_ms() const { return last_locked_ms_.load(); }
    const LocalMapperStats& stats() const { return stats_; }
    const LocalEyeHeightStats& eye_height_stats() const { return eye_height_.stats(); }
    // Drops the views kept for alignment (the recording is over). The caller holds the map lock.
    void release_views() { aligner_.release_all(map_); }

  private:
    void cull_recent_points(data::KeyframeId current);
    void triangulate(data::KeyframeId current);
    void fuse_duplicates(data::KeyframeId current);
    PreparedBundle prepare_local_bundle(data::KeyframeId current);
    void cull_keyframes(data::KeyframeId current);
    void release_provisional_points();  // tracking may use them from now on

    const SlamContext& ctx_;
    data::Map& map_;
    bool align_;
    ObservationAligner aligner_;
    LocalEyeHeight eye_height_;
    std::deque<data::PointId> recent_points_;
    std::vector<data::PointId> provisional_;  // triangulated for the keyframe being mapped
    LocalMapperStats stats_;
    std::atomic<bool> interrupt_{false};
    std::atomic<bool> adjusting_{false};
    std::atomic<double> last_locked_ms_{0};
};

}  // namespace blindnav::slam
