#include "core/slam/frame.hpp"

#include <algorithm>

namespace blindnav::slam {

int Frame::matched() const {
    return static_cast<int>(
        std::count_if(points.begin(), points.end(), [](data::PointId p) { return p != data::kNone; }));
}

void index_features(Frame& frame, int width, int height) {
    frame.grid = feature::FeatureGrid(frame.features, width, height);
    frame.reset_matches();
}

}  // namespace blindnav::slam
