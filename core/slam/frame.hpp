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

namespace blindnav::slam {

struct Frame {
    std::uint64_t index = 0;
    Timestamp stamp;
    feature::Features features;
    feature::FeatureGrid grid;
    Eigen::Isometry3d world_to_camera = Eigen::Isometry3d::Identity();
    std::vector<data::PointId> points;  // per feature, kNone when unmatched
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

}  // namespace blindnav::slam
