#include "core/slam/readout_correction.hpp"

#include <algorithm>

#include "core/camera/rolling_shutter.hpp"
#include "core/slam/map_tracking.hpp"

namespace blindnav::slam {
Eigen::Vector3d median_rate(const std::deque<Eigen::Vector3d>& rates) {
    if (rates.empty())
        return Eigen::Vector3d::Zero();
    if (rates.size() < 3)
        return rates.back();
    Eigen::Vector3d m;
    for (int a = 0; a < 3; ++a) {
        const double x = rates[0](a), y = rates[1](a), z = rates[2](a);
        m(a) = std::max(std::min(x, y), std::min(std::max(x, y), z));
    }
    return m;
}

void ReadoutCorrection::restart(const Frame& frame) {
    last_pose_ = frame.world_to_camera;
    last_stamp_ = frame.stamp;
    rates_.clear();
}

int ReadoutCorrection::correct(const SlamContext& ctx, const data::Map& map, Frame& frame, int inliers,
                               int min_inliers) {
    const Eigen::Isometry3d as_read_pose = frame.world_to_camera;
    const double seconds = frame.stamp - last_stamp_;
    if (ctx.shutter.active() && seconds > 0) {
        rates_.push_back(camera::angular_velocity_between(last_pose_, as_read_pose, seconds));
        if (rates_.size() > 3)
            rates_.pop_front();
    }
    last_pose_ = as_read_pose;
    last_stamp_ = frame.stamp;
    if (!ctx.shutter.active() || rates_.empty())
        return inliers;
    const std::vector<data::PointId> as_read_points = frame.points;
    correct_rolling_shutter(ctx, frame, median_rate(rates_));
    const int corrected = optimize_and_prune(ctx, map, frame);
    if (corrected >= std::min(inliers, min_inliers))
        return corrected;
    // Fewer points fit the corrected rows than the rows as read: keep what was read.
    correct_rolling_shutter(ctx, frame, Eigen::Vector3d::Zero());
    frame.world_to_camera = as_read_pose;
    frame.points = as_read_points;
    return inliers;
}

}  // namespace blindnav::slam
