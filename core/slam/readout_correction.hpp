#pragma once
// A rolling shutter's frames, corrected once tracked: record mode (Tracker) and localization mode
// (Localizer) alike.
//
// Each frame is tracked from its rows as read. The head's rotation rate is the rotation between
// this pose and the last one, both tracked so, over the time between them (the median of the
// last three, which drops one that a turn's few points put a rad/s off). The frame's features
// are then corrected for that rate (correct_rolling_shutter) and its pose solved again from them:
// what the frame gives on (its pose, its sightings, a keyframe) is what a global shutter would
// have seen. Tracking itself stays on the rows as read: a rate predicted from corrected poses, or
// solved with the pose, fed back through the map and drifted by several rad/s
// (docs/measurements.md, "Rolling shutter").

#include <deque>
#include <optional>

#include <Eigen/Geometry>

#include "core/common/timestamp.hpp"
#include "core/data/map.hpp"
#include "core/slam/frame.hpp"
#include "core/slam/slam_context.hpp"

namespace blindnav::slam {

// Per axis, the median of the last three rates (the newest when there are fewer; zero for none).
Eigen::Vector3d median_rate(const std::deque<Eigen::Vector3d>& rates);

class ReadoutCorrection {
  public:
    // `frame` was just tracked from its rows as read (frame.world_to_camera), on `inliers` points,
    // and follows the frame given last (tracking went on). Corrects it (a global shutter: nothing)
    // and returns the inliers of the pose it keeps: the corrected one, unless fewer points fit it
    // than min(inliers, min_inliers), when the frame stays as read. The caller holds the map's lock.
    int correct(const SlamContext& context, const data::Map& map, Frame& frame, int inliers, int min_inliers);
    // Tracking starts again at `frame` (initialized, relocalized): it is kept as read.
    void restart(const Frame& frame);

    // The last frame's pose as tracked from its rows as read: the motion model predicts from these.
    const Eigen::Isometry3d& last_as_read_pose() const { return last_pose_; }
    // The map moved under the tracker (loop closing, a segment merged): the last pose follows.
    void set_last_as_read_pose(const Eigen::Isometry3d& pose) { last_pose_ = pose; }

  private:
    Eigen::Isometry3d last_pose_ = Eigen::Isometry3d::Identity();
    Timestamp last_stamp_;
    std::deque<Eigen::Vector3d> rates_;  // between the last poses as read, newest last
};

}  // namespace blindnav::slam
