#include "core/slam/frame.hpp"

#include <algorithm>

namespace blindnav::slam {

int Frame::matched() const {
    return static_cast<int>(
        std::count_if(points.begin(), points.end(), [](data::PointId p) { return p != data::kNone; }));
}

data::Keyframe::Pyramid kept_pyramid(const Frame& frame) {
    if (!frame.pyramid)
        return nullptr;
    auto levels = std::make_shared<std::vector<cv::Mat>>();
    levels->reserve(frame.pyramid->size());
    for (const cv::Mat& level : *frame.pyramid)
        levels->push_back(level.clone());
    return levels;
}

void index_features(Frame& frame, int width, int height) {
    frame.grid = feature::FeatureGrid(frame.features, width, height);
    frame.reset_matches();
}

void index_features(const SlamContext& ctx, Frame& frame) {
    frame.as_read.clear();
    frame.row_time.clear();
    frame.angular_velocity.setZero();
    if (ctx.shutter.active()) {
        frame.as_read = frame.features.undistorted;
        frame.row_time.reserve(frame.features.size());
        for (const cv::KeyPoint& k : frame.features.keypoints)
            frame.row_time.push_back(ctx.shutter.row_time(k.pt.y));
    }
    index_features(frame, ctx.width, ctx.height);
}

void correct_rolling_shutter(const SlamContext& ctx, Frame& frame, const Eigen::Vector3d& angular_velocity) {
    if (frame.as_read.size() != frame.features.size())
        return;
    frame.angular_velocity = angular_velocity;
    for (std::size_t i = 0; i < frame.as_read.size(); ++i) {
        frame.features.undistorted[i] =
            camera::to_middle_row(ctx.camera, frame.as_read[i], frame.row_time[i], angular_velocity);
    }
    frame.grid = feature::FeatureGrid(frame.features, ctx.width, ctx.height);
}

}  // namespace blindnav::slam
