#include "core/slam/frame_refinement.hpp"

#include "core/optimize/pose_optimizer.hpp"

namespace blindnav::slam {

std::vector<PointSighting> sightings_of(const Frame& frame) {
    std::vector<PointSighting> out;
    for (std::size_t i = 0; i < frame.points.size(); ++i) {
        if (frame.points[i] == data::kNone)
            continue;
        const Eigen::Vector2d& px = frame.features.undistorted[i];
        out.push_back({frame.points[i], static_cast<float>(px.x()), static_cast<float>(px.y()),
                       frame.features.keypoints[i].octave});
    }
    return out;
}

std::optional<Eigen::Isometry3d> refine_frame_pose(const SlamContext& context, const data::Map& map,
                                                   const std::vector<PointSighting>& sightings,
                                                   const Eigen::Isometry3d& world_to_camera,
                                                   int min_inliers) {
    std::vector<optimize::PoseObservation> observations;
    observations.reserve(sightings.size());
    for (const PointSighting& s : sightings) {
        const data::MapPoint* p = map.point(s.point);
        if (p == nullptr)
            continue;
        observations.push_back({Eigen::Vector2d(s.x, s.y), p->position(),
                                1.0 / context.level_sigma2[static_cast<std::size_t>(s.level)], false});
    }
    if (static_cast<int>(observations.size()) < min_inliers)
        return std::nullopt;
    Eigen::Isometry3d pose = world_to_camera;
    if (optimize::optimize_pose(context.camera, observations, pose) < min_inliers)
        return std::nullopt;
    return pose;
}

}  // namespace blindnav::slam
