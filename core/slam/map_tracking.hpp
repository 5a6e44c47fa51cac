#pragma once
// The steps of tracking one frame against a map that record mode (Tracker) and localization mode
// (Localizer) share. None of them modifies the map: a stored map stays exactly as it was loaded.
// Callers hold the map's lock where another thread may write it.

#include <optional>
#include <vector>

#include "core/data/map.hpp"
#include "core/slam/frame.hpp"
#include "core/slam/slam_context.hpp"

namespace blindnav::slam {

// Where a map point appears in the image of a camera at `world_to_camera` (ideal pinhole, as the
// undistorted keypoints): nothing when it is behind the camera or outside the image.
std::optional<Eigen::Vector2d> pixel_in_image(const SlamContext& ctx,
                                              const Eigen::Isometry3d& world_to_camera,
                                              const Eigen::Vector3d& point);

// Robust pose-only refinement of frame.world_to_camera on its matched points; outliers are unmatched.
// Returns the number of inliers.
int optimize_and_prune(const SlamContext& ctx, const data::Map& map, Frame& frame);

// Matches the points seen in `last` into `frame` by projecting them at frame.world_to_camera (the
// prediction). Returns the number of matches.
int match_from_frame(const SlamContext& ctx, const data::Map& map, const Frame& last, Frame& frame,
                     double radius);

// Matches the features of `kf` that see a map point against all of the frame's features by
// descriptor (ratio test, one-to-one, consistent rotation). Replaces the frame's matches.
int match_keyframe_brute_force(const data::Keyframe& kf, Frame& frame, double ratio);

// Global relocalization against the candidates, in order: descriptor matching, PnP with RANSAC, robust
// refinement. Returns the keyframe the accepted pose was found from.
std::optional<data::KeyframeId> relocalize_against(const SlamContext& ctx, const data::Map& map, Frame& frame,
                                                   const std::vector<data::KeyframeId>& candidates,
                                                   int min_inliers);

struct LocalMapResult {
    int inliers = 0;
    data::KeyframeId reference = data::kNone;  // the keyframe sharing most points with the frame
    std::vector<data::PointId> in_view;        // points predicted visible (for the recorder's statistics)
    std::vector<data::PointId> newly_matched;  // of those, the ones matched
};
// Local map tracking: projects the points of the keyframes that share points with the frame, and of
// their best covisible neighbours (plus `extra_keyframes`), matches them, refines the pose.
LocalMapResult track_local_map(const SlamContext& ctx, const data::Map& map, Frame& frame,
                               const std::vector<data::KeyframeId>& extra_keyframes = {});

}  // namespace blindnav::slam
