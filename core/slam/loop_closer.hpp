#pragma once
// Loop closing in record mode: when the helper's walk comes back to a place mapped long before (the
// square loop), the drift accumulated since is measured and removed.
//   detection   keyframes mapped long ago (not covisible with the new one) whose estimated position
//               is near and whose view direction is similar; the route's own drift is small enough
//               (well under 1 % here) for this to find the revisit without a pre-trained vocabulary
//   geometry    map points matched by descriptor between the two neighbourhoods, a Sim(3) between
//               them by RANSAC over Umeyama fits, accepted only with enough inliers
//   correction  a Sim(3) pose graph over every keyframe (route order and strong covisibility edges,
//               plus the loop edge) spreads the correction along the route; points move with their
//               reference keyframe; matched points are fused. The recorder's final global bundle
//               adjustment then refines the closed map.

#include <map>
#include <optional>
#include <vector>

#include <Eigen/Geometry>

#include "core/common/sim3.hpp"
#include "core/data/map.hpp"
#include "core/slam/slam_context.hpp"

namespace blindnav::slam {

struct LoopClosingOptions {
    int min_keyframes_apart = 25;         // in route order: not the neighbourhood one just walked
    double search_radius_fraction = 0.1;  // of the path walked so far (drift grows with it)
    double max_view_angle_deg = 100;
    int min_inliers = 30;
    double inlier_distance_fraction = 0.03;  // of the loop keyframe's median point depth
    int ransac_iterations = 300;
    int cooldown_keyframes = 15;  // after a closure, do not search again for this many keyframes
};

struct LoopCandidate {
    data::KeyframeId current = data::kNone, loop = data::kNone;
    Sim3 correction;                                             // current's side of the map -> loop's side
    std::vector<std::pair<data::PointId, data::PointId>> fused;  // inlier matches: (current's, loop's)
};

struct LoopClosure {
    data::KeyframeId current = data::kNone, loop = data::kNone;
    int inliers = 0;
    Sim3 correction;              // current's side of the map -> loop's side, before the pose graph
    double correction_units = 0;  // how far the current keyframe moved (map units)
    std::map<data::KeyframeId, Eigen::Isometry3d> old_poses;  // world-to-camera before correction
};

class LoopCloser {
  public:
    LoopCloser(const SlamContext& context, data::Map& map, LoopClosingOptions options = {});

    // Looks for a loop at `current` (just processed by local mapping). Takes the map lock.
    std::optional<LoopCandidate> detect(data::KeyframeId current);
    // Corrects the map for a detected loop. Takes the map lock; the caller keeps tracking paused
    // (the tracker's last pose is re-anchored from `old_poses` before it tracks again).
    std::optional<LoopClosure> close(const LoopCandidate& loop);
    int loops() const { return loops_; }

  private:
    std::vector<data::KeyframeId> candidates(const data::Keyframe& current,
                                             const std::vector<data::KeyframeId>& order,
                                             std::size_t current_index) const;
    std::vector<std::pair<data::PointId, data::PointId>> match_points(const data::Keyframe& current,
                                                                      const data::Keyframe& loop) const;
    std::optional<Sim3> estimate(const std::vector<std::pair<data::PointId, data::PointId>>& pairs,
                                 double threshold, std::vector<std::size_t>* inliers) const;
    void correct(const LoopClosure& closure,
                 const std::vector<std::pair<data::PointId, data::PointId>>& fused);

    const SlamContext& ctx_;
    data::Map& map_;
    LoopClosingOptions options_;
    int loops_ = 0;
    int since_last_ = 1 << 20;
};

}  // namespace blindnav::slam
