#include "core/slam/map_initializer.hpp"

#include <algorithm>

#include "core/optimize/bundle_adjuster.hpp"
#include "core/slam/map_maintenance.hpp"

namespace blindnav::slam {

std::optional<InitialMap> create_initial_map(const SlamContext& ctx, data::Map& map, const Frame& first,
                                             const Frame& second, const solve::TwoViewResult& tv, int segment,
                                             std::string* reason) {
    data::Keyframe& k1 = map.add_keyframe(first.index, first.stamp, first.features,
                                          Eigen::Isometry3d::Identity(), ctx.width, ctx.height);
    data::Keyframe& k2 = map.add_keyframe(second.index, second.stamp, second.features,
                                          tv.camera2_from_camera1, ctx.width, ctx.height);
    k1.set_pyramid(first.pyramid);  // the initialization's reference keeps its own copy
    k2.set_pyramid(kept_pyramid(second));
    k1.set_segment(segment);
    k2.set_segment(segment);
    for (auto [kf, frame] : {std::pair{&k1, &first}, std::pair{&k2, &second}}) {
        if (!frame->row_time.empty())
            kf->set_readout_correction(frame->angular_velocity, frame->features.undistorted);
    }
    std::vector<data::PointId> created;
    for (std::size_t i = 0; i < tv.points.size(); ++i) {
        data::MapPoint& p = map.add_point(tv.points[i], k1.id());
        map.associate(k1.id(), static_cast<std::size_t>(tv.pairs[i].first), p.id());
        map.associate(k2.id(), static_cast<std::size_t>(tv.pairs[i].second), p.id());
        created.push_back(p.id());
    }
    for (data::PointId p : created)
        map.update_point_appearance(p, ctx.level_scales);
    map.update_covisibility(k1.id());
    map.update_covisibility(k2.id());

    global_bundle_adjustment(ctx, map, 20, segment);
    // The adjustment may have removed some (outliers).
    created.erase(std::remove_if(created.begin(), created.end(),
                                 [&](data::PointId p) { return map.point(p) == nullptr; }),
                  created.end());

    // Scale: median depth of the first keyframe's points becomes 1.
    std::vector<double> depths;
    for (data::PointId id : k1.points()) {
        if (const data::MapPoint* p = map.point(id))
            depths.push_back((k1.world_to_camera() * p->position()).z());
    }
    const int tracked = k2.tracked_points();
    auto discard = [&](const std::string& why) -> std::optional<InitialMap> {
        if (reason != nullptr)
            *reason = why;
        for (data::PointId p : created)
            map.erase_point(p);
        map.erase_keyframe(k2.id());
        map.erase_keyframe(k1.id());
        return std::nullopt;
    };
    if (depths.size() < 50 || tracked < 50)
        return discard("only " + std::to_string(tracked) + " points survive the first bundle adjustment");
    std::nth_element(depths.begin(), depths.begin() + static_cast<long>(depths.size() / 2), depths.end());
    const double median = depths[depths.size() / 2];
    if (!(median > 0))
        return discard("negative median depth");
    const double s = 1.0 / median;
    Eigen::Isometry3d t2 = k2.world_to_camera();
    t2.translation() *= s;
    k2.set_world_to_camera(t2);
    for (data::PointId id : created) {
        data::MapPoint* p = map.point(id);
        p->set_position(p->position() * s);
        map.update_point_appearance(id, ctx.level_scales);
    }
    return InitialMap{k1.id(), k2.id()};
}

}  // namespace blindnav::slam
