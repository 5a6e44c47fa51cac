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

}  // namespace blindnav::slam
