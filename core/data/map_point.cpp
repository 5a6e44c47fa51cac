#include "core/data/map_point.hpp"

#include <algorithm>
#include <cmath>

namespace blindnav::data {

int MapPoint::predict_level(double d, double scale_factor, int levels) const {
    const double ratio = max_distance_ / std::max(d, 1e-9);
    const int level = static_cast<int>(std::ceil(std::log(ratio) / std::log(scale_factor)));
    return std::clamp(level, 0, levels - 1);
}

}  // namespace blindnav::data
