#include "core/slam/map_maintenance.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace blindnav::slam {
namespace {

// How many of `directions` lie within the angle of cosine `min_cos` of directions[i], itself included.
double alike_views(const std::vector<Eigen::Vector3d>& directions, std::size_t i, double min_cos) {
    double n = 0;
    for (const Eigen::Vector3d& d : directions)
        n += d.dot(directions[i]) > min_cos ? 1 : 0;
    return std::max(n, 1.0);
}

}  // namespace

PreparedBundle prepare_bundle(const SlamContext& ctx, const data::Map& map,
                              const std::set<data::KeyframeId>& active, data::KeyframeId gauge,
                              const std::vector<data::PointId>& extra_points) {
    PreparedBundle out;
    optimize::BaProblem& ba = out.problem;
    std::map<data::KeyframeId, std::size_t> cam_index;
    std::map<data::PointId, std::size_t> point_index;
    auto camera_of = [&](data::KeyframeId id) {
        auto it = cam_index.find(id);
        if (it != cam_index.end())
            return it->second;
        const data::Keyframe* kf = map.keyframe(id);
        ba.cameras.push_back({kf->world_to_camera(), active.count(id) == 0 || id == gauge});
        out.cameras.push_back(id);
        cam_index[id] = ba.cameras.size() - 1;
        return ba.cameras.size() - 1;
    };
    for (data::KeyframeId id : active) {
        const data::Keyframe* kf = map.keyframe(id);
        if (kf == nullptr)
            continue;
        camera_of(id);
        for (data::PointId p : kf->points()) {
            if (p == data::kNone || point_index.count(p))
                continue;
            const data::MapPoint* mp = map.point(p);
            if (mp == nullptr)
                continue;
            point_index[p] = ba.points.size();
            ba.points.push_back(mp->position());
            out.points.push_back(p);
        }
    }
    for (data::PointId p : extra_points) {
        const data::MapPoint* mp = map.point(p);
        if (mp == nullptr || point_index.count(p))
            continue;
        point_index[p] = ba.points.size();
        ba.points.push_back(mp->position());
        out.points.push_back(p);
    }
    // Reserved exactly: growth by doubling would leave up to half of the largest array here (a
    // global adjustment's, some 150,000 observations) unused while the solve runs.
    std::size_t observation_count = 0;
    for (data::PointId p : out.points)
        observation_count += map.point(p)->observations().size();
    ba.observations.reserve(observation_count);
    const bool sharing = ctx.shared_view_deg > 0;
    const double shared_cos = std::cos(ctx.shared_view_deg * M_PI / 180);
    std::vector<Eigen::Vector3d> directions;  // of the point from each keyframe that sees it
    for (std::size_t pi = 0; pi < out.points.size(); ++pi) {
        const data::MapPoint* mp = map.point(out.points[pi]);
        directions.clear();
        if (sharing) {
            for (const auto& [kf_id, f] : mp->observations()) {
                if (const data::Keyframe* kf = map.keyframe(kf_id))
                    directions.push_back((mp->position() - kf->centre()).normalized());
            }
        }
        std::size_t di = 0;  // index into directions: the keyframes that exist, in the same order
        for (const auto& [kf_id, f] : mp->observations()) {
            const data::Keyframe* kf = map.keyframe(kf_id);
            if (kf == nullptr)
                continue;
            const std::size_t ci = camera_of(kf_id);
            const auto feature = static_cast<std::size_t>(f);
            const auto& kp = kf->features().keypoints[feature];
            const double sigma = kf->refined(feature) ? ctx.aligned_sigma : 1.0;
            const double information =
                1.0 / (sigma * sigma * ctx.level_sigma2[static_cast<std::size_t>(kp.octave)]);
            const double share = sharing ? 1.0 / alike_views(directions, di, shared_cos) : 1.0;
            ++di;
            ba.observations.push_back(
                {ci, pi, kf->features().undistorted[feature], information, false, share});
        }
    }
    return out;
}

bool solve_bundle(const SlamContext& ctx, PreparedBundle& bundle, const optimize::BaOptions& options) {
    if (bundle.problem.observations.empty())
        return false;
    return optimize::bundle_adjust(ctx.camera, bundle.problem, options);
}

int apply_bundle(const SlamContext& ctx, data::Map& map, const PreparedBundle& bundle) {
    const optimize::BaProblem& ba = bundle.problem;
    for (std::size_t ci = 0; ci < bundle.cameras.size(); ++ci) {
        data::Keyframe* kf = map.keyframe(bundle.cameras[ci]);
        if (kf != nullptr && !ba.cameras[ci].fixed)
            kf->set_world_to_camera(ba.cameras[ci].world_to_camera);
    }
    for (std::size_t pi = 0; pi < bundle.points.size(); ++pi) {
        if (data::MapPoint* p = map.point(bundle.points[pi]))
            p->set_position(ba.points[pi]);
    }
    int removed = 0;
    for (const optimize::BaObservation& o : ba.observations) {
        if (!o.outlier)
            continue;
        const data::MapPoint* p = map.point(bundle.points[o.point]);
        if (p == nullptr || p->observations().count(bundle.cameras[o.camera]) == 0)
            continue;
        map.erase_observation(bundle.cameras[o.camera], bundle.points[o.point]);
        ++removed;
    }
    for (data::PointId id : bundle.points) {
        if (map.point(id) != nullptr)
            map.update_point_appearance(id, ctx.level_scales);
    }
    return removed;
}

std::optional<PreparedBundle> prepare_global_bundle(const SlamContext& ctx, const data::Map& map,
                                                    int segment) {
    const auto order = segment < 0 ? map.keyframes_in_order() : map.keyframes_in_order(segment);
    if (order.empty())
        return std::nullopt;
    const std::set<data::KeyframeId> all(order.begin(), order.end());
    return prepare_bundle(ctx, map, all, order.front());
}

void apply_global_bundle(const SlamContext& ctx, data::Map& map, const PreparedBundle& bundle) {
    apply_bundle(ctx, map, bundle);
    for (data::KeyframeId id : map.keyframes_in_order())
        map.update_covisibility(id);
}

void global_bundle_adjustment(const SlamContext& ctx, data::Map& map, int iterations, int segment) {
    std::optional<PreparedBundle> bundle = prepare_global_bundle(ctx, map, segment);
    if (bundle && solve_bundle(ctx, *bundle, {.iterations = iterations}))
        apply_global_bundle(ctx, map, *bundle);
}

}  // namespace blindnav::slam
