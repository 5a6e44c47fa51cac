#pragma once
// The poses of a recording's frames, solved again against the finished map.
//
// A tracked frame is kept as a pose relative to its reference keyframe, taken when it was tracked.
// Later adjustments move the keyframe and the points around it, and the relative pose goes along
// as it was: right while the map around the keyframe moves rigidly with it, wrong where the map
// the frame was tracked against was itself off and has been corrected since. Threaded, on U seed 1
// (issue 4), frames resting on one keyframe for 24 frames of a turn ended 2-22 cm off while every
// keyframe was within 3 cm. Each frame therefore keeps the points its pose rested on, and when the
// recording ends its pose is solved again, alone, against those points' final positions.

#include <optional>
#include <vector>

#include <Eigen/Geometry>

#include "core/data/map.hpp"
#include "core/slam/frame.hpp"
#include "core/slam/slam_context.hpp"

namespace blindnav::slam {

// A map point seen by a frame: where (undistorted pixel) and at which pyramid level. Floats: a
// recording keeps some 500 per frame.
struct PointSighting {
    data::PointId point = data::kNone;
    float x = 0, y = 0;
    int level = 0;
};

// The frame's matched points (its inliers, once tracked).
std::vector<PointSighting> sightings_of(const Frame& frame);

// The frame's pose against the sightings' points as they are now, started from `world_to_camera`.
// Nothing when fewer than `min_inliers` of them are still in the map and fit the solved pose (the
// caller keeps the pose it had). Points culled or merged into others since are left out.
std::optional<Eigen::Isometry3d> refine_frame_pose(const SlamContext& context, const data::Map& map,
                                                   const std::vector<PointSighting>& sightings,
                                                   const Eigen::Isometry3d& world_to_camera, int min_inliers);

}  // namespace blindnav::slam
