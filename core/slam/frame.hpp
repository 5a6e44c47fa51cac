#pragma once
// The frame being tracked: its features, the map point matched to each feature, and its pose.

#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "core/common/timestamp.hpp"
#include "core/data/ids.hpp"
#include "core/data/keyframe.hpp"
#include "core/feature/feature_grid.hpp"
#include "core/feature/features.hpp"
#include "core/slam/slam_context.hpp"

namespace blindnav::slam {

struct Frame {
    std::uint64_t index = 0;
    Timestamp stamp;
    feature::Features features;
    feature::FeatureGrid grid;
    Eigen::Isometry3d world_to_camera = Eigen::Isometry3d::Identity();
    std::vector<data::PointId> points;  // per feature, kNone when unmatched
    // Rolling shutter only (empty otherwise): per feature, its undistorted position as read and
    // when its row was read (seconds after the middle row). Once the frame is tracked,
    // features.undistorted holds the positions corrected for `angular_velocity`, the head's
    // rotation while the rows were read (correct_rolling_shutter).
    std::vector<Eigen::Vector2d> as_read;
    std::vector<double> row_time;
    Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();
    // The levels the features came from (recording only). Shallow: they share the extractor's
    // buffers and the caller's image, so they hold only while this frame is tracked; whatever keeps
    // the view longer (a keyframe, the initialization's reference) takes kept_pyramid().
    data::Keyframe::Pyramid pyramid;

    void reset_matches() { points.assign(features.size(), data::kNone); }
    int matched() const;
};

// A deep copy of the frame's pyramid, or null without one.
data::Keyframe::Pyramid kept_pyramid(const Frame& frame);

// Builds the grid over the features (call once the features are set).
void index_features(Frame& frame, int width, int height);

// For a rolling-shutter camera (context.shutter), keeps where the features were read and when,
// then indexes them (index_features). Call once the features are extracted.
void index_features(const SlamContext& context, Frame& frame);

// Moves the features to where the middle row would have seen them had the camera turned at
// `angular_velocity` during the readout, and re-indexes them; matches are kept. Nothing for a
// global shutter.
void correct_rolling_shutter(const SlamContext& context, Frame& frame,
                             const Eigen::Vector3d& angular_velocity);

}  // namespace blindnav::slam
