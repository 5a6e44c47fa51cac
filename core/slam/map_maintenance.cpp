#include "core/slam/map_maintenance.hpp"

#include <map>

#include "core/optimize/bundle_adjuster.hpp"

namespace blindnav::slam {

int bundle_adjust_keyframes(const SlamContext& ctx, data::Map& map, const std::set<data::KeyframeId>& active,
                            data::KeyframeId gauge, int iterations) {
    optimize::BaProblem ba;
    std::map<data::KeyframeId, std::size_t> cam_index;
    std::map<data::PointId, std::size_t> point_index;
    std::vector<data::KeyframeId> cams;
    std::vector<data::PointId> pts;
    auto camera_of = [&](data::KeyframeId id) {
        auto it = cam_index.find(id);
        if (it != cam_index.end()) return it->second;
        const data::Keyframe* kf = map.keyframe(id);
        ba.cameras.push_back({kf->world_to_camera(), active.count(id) == 0 || id == gauge});
        cams.push_back(id);
        cam_index[id] = ba.cameras.size() - 1;
        return ba.cameras.size() - 1;
    };
    for (data::KeyframeId id : active) {
        const data::Keyframe* kf = map.keyframe(id);
        if (kf == nullptr) continue;
        camera_of(id);
        for (data::PointId p : kf->points()) {
            if (p == data::kNone || point_index.count(p)) continue;
            const data::MapPoint* mp = map.point(p);
            if (mp == nullptr) continue;
            point_index[p] = ba.points.size();
            ba.points.push_back(mp->position());
            pts.push_back(p);
        }
    }
    for (std::size_t pi = 0; pi < pts.size(); ++pi) {
        const data::MapPoint* mp = map.point(pts[pi]);
        for (const auto& [kf_id, f] : mp->observations()) {
            const data::Keyframe* kf = map.keyframe(kf_id);
            if (kf == nullptr) continue;
            const std::size_t ci = camera_of(kf_id);
            const auto& kp = kf->features().keypoints[static_cast<std::size_t>(f)];
            ba.observations.push_back({ci, pi, kf->features().undistorted[static_cast<std::size_t>(f)],
                                       1.0 / ctx.level_sigma2[static_cast<std::size_t>(kp.octave)], false});
        }
    }
    if (ba.observations.empty()) return 0;
    if (!optimize::bundle_adjust(ctx.camera, ba, {iterations, true})) return 0;
    for (std::size_t ci = 0; ci < cams.size(); ++ci) {
        if (!ba.cameras[ci].fixed) map.keyframe(cams[ci])->set_world_to_camera(ba.cameras[ci].world_to_camera);
    }
    for (std::size_t pi = 0; pi < pts.size(); ++pi) map.point(pts[pi])->set_position(ba.points[pi]);
    int removed = 0;
    for (const optimize::BaObservation& o : ba.observations) {
        if (!o.outlier) continue;
        if (map.point(pts[o.point]) == nullptr) continue;
        map.erase_observation(cams[o.camera], pts[o.point]);
        ++removed;
    }
    for (std::size_t pi = 0; pi < pts.size(); ++pi) {
        if (map.point(pts[pi]) != nullptr) map.update_point_appearance(pts[pi], ctx.level_scales);
    }
    return removed;
}

void global_bundle_adjustment(const SlamContext& ctx, data::Map& map, int iterations) {
    const auto order = map.keyframes_in_order();
    if (order.empty()) return;
    const std::set<data::KeyframeId> all(order.begin(), order.end());
    bundle_adjust_keyframes(ctx, map, all, order.front(), iterations);
    for (data::KeyframeId id : order) map.update_covisibility(id);
}

}  // namespace blindnav::slam
