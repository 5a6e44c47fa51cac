#include "core/slam/loop_closer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>

#include "core/common/splitmix64.hpp"
#include "core/feature/features.hpp"
#include "core/optimize/pose_graph.hpp"

namespace blindnav::slam {
namespace {

Sim3 from_pose(const Eigen::Isometry3d& world_to_camera) {
    Sim3 s;
    s.rotation = world_to_camera.linear();
    s.translation = world_to_camera.translation();
    return s;
}

Eigen::Vector3d view_direction(const data::Keyframe& kf) {
    return kf.camera_to_world().linear().col(2);
}

Sim3 umeyama(const std::vector<Eigen::Vector3d>& from, const std::vector<Eigen::Vector3d>& to) {
    Eigen::Matrix3Xd a(3, from.size()), b(3, to.size());
    for (std::size_t k = 0; k < from.size(); ++k) {
        a.col(static_cast<Eigen::Index>(k)) = from[k];
        b.col(static_cast<Eigen::Index>(k)) = to[k];
    }
    return Sim3::from_matrix(Eigen::umeyama(a, b, true));
}

std::set<data::PointId> neighbourhood_points(const data::Map& map, const data::Keyframe& kf) {
    std::set<data::PointId> points;
    std::vector<data::KeyframeId> kfs = kf.best_covisible(5);
    kfs.push_back(kf.id());
    for (data::KeyframeId id : kfs) {
        if (const data::Keyframe* k = map.keyframe(id)) {
            for (data::PointId p : k->points()) {
                const data::MapPoint* mp = map.point(p);
                if (p != data::kNone && mp != nullptr && !mp->bad())
                    points.insert(p);
            }
        }
    }
    return points;
}

}  // namespace

LoopCloser::LoopCloser(const SlamContext& context, data::Map& map, LoopClosingOptions options)
    : ctx_(context), map_(map), options_(options) {}

std::vector<data::KeyframeId> LoopCloser::candidates(const data::Keyframe& current,
                                                     const std::vector<data::KeyframeId>& order,
                                                     std::size_t current_index) const {
    double walked = 0;
    for (std::size_t k = 1; k <= current_index; ++k)
        walked += (map_.keyframe(order[k])->centre() - map_.keyframe(order[k - 1])->centre()).norm();
    const double radius = options_.search_radius_fraction * walked;
    const double cos_max = std::cos(options_.max_view_angle_deg * M_PI / 180);
    const auto& covisible = current.covisibility();
    std::vector<std::pair<double, data::KeyframeId>> near;
    for (std::size_t k = 0; k + static_cast<std::size_t>(options_.min_keyframes_apart) <= current_index;
         ++k) {
        const data::Keyframe* kf = map_.keyframe(order[k]);
        // Another segment's positions are in its own coordinates (MapMerger joins segments).
        if (kf == nullptr || kf->bad() || covisible.count(kf->id()) || kf->segment() != current.segment())
            continue;
        const double d = (kf->centre() - current.centre()).norm();
        if (d > radius || view_direction(*kf).dot(view_direction(current)) < cos_max)
            continue;
        near.emplace_back(d, kf->id());
    }
    std::sort(near.begin(), near.end());
    std::vector<data::KeyframeId> out;
    for (std::size_t k = 0; k < near.size() && k < 3; ++k)
        out.push_back(near[k].second);
    return out;
}

std::vector<std::pair<data::PointId, data::PointId>> LoopCloser::match_points(
    const data::Keyframe& current, const data::Keyframe& loop) const {
    const std::set<data::PointId> mine = neighbourhood_points(map_, current);
    std::vector<data::PointId> theirs;
    for (data::PointId p : neighbourhood_points(map_, loop)) {
        if (!mine.count(p))
            theirs.push_back(p);
    }
    std::vector<std::pair<data::PointId, data::PointId>> pairs;
    std::map<data::PointId, std::pair<int, data::PointId>> taken;  // their point -> best distance, mine
    for (data::PointId a : mine) {
        const feature::Descriptor& da = map_.point(a)->descriptor();
        int best = 256, second = 256;
        data::PointId best_id = data::kNone;
        for (data::PointId b : theirs) {
            const int d = feature::hamming(da, map_.point(b)->descriptor());
            if (d < best) {
                second = best;
                best = d;
                best_id = b;
            } else if (d < second) {
                second = d;
            }
        }
        if (best_id == data::kNone || best > 50 || best > 0.75 * second)
            continue;
        auto [it, fresh] = taken.emplace(best_id, std::make_pair(best, a));
        if (!fresh && best < it->second.first)
            it->second = {best, a};
    }
    for (const auto& [b, da] : taken)
        pairs.emplace_back(da.second, b);
    return pairs;
}

std::optional<Sim3> LoopCloser::estimate(const std::vector<std::pair<data::PointId, data::PointId>>& pairs,
                                         double threshold, std::vector<std::size_t>* inliers) const {
    if (pairs.size() < static_cast<std::size_t>(options_.min_inliers))
        return std::nullopt;
    std::vector<Eigen::Vector3d> from, to;
    for (const auto& [a, b] : pairs) {
        from.push_back(map_.point(a)->position());
        to.push_back(map_.point(b)->position());
    }
    const auto count = [&](const Sim3& s, std::vector<std::size_t>* in) {
        std::size_t n = 0;
        for (std::size_t k = 0; k < from.size(); ++k) {
            if ((s.apply(from[k]) - to[k]).norm() < threshold) {
                ++n;
                if (in)
                    in->push_back(k);
            }
        }
        return n;
    };
    SplitMix64 rng{0x5eed100cull + pairs.size()};  // repeatable
    std::size_t best = 0;
    Sim3 best_fit;
    for (int it = 0; it < options_.ransac_iterations; ++it) {
        std::size_t k[3];
        for (auto& x : k)
            x = rng.next() % from.size();
        if (k[0] == k[1] || k[1] == k[2] || k[0] == k[2])
            continue;
        const Sim3 s = umeyama({from[k[0]], from[k[1]], from[k[2]]}, {to[k[0]], to[k[1]], to[k[2]]});
        if (!std::isfinite(s.scale) || s.scale <= 0)
            continue;
        const std::size_t n = count(s, nullptr);
        if (n > best) {
            best = n;
            best_fit = s;
        }
    }
    if (best < static_cast<std::size_t>(options_.min_inliers))
        return std::nullopt;
    // Refit on every inlier, then recount.
    std::vector<std::size_t> in;
    count(best_fit, &in);
    std::vector<Eigen::Vector3d> f, t;
    for (std::size_t k : in) {
        f.push_back(from[k]);
        t.push_back(to[k]);
    }
    const Sim3 refined = umeyama(f, t);
    inliers->clear();
    if (count(refined, inliers) < static_cast<std::size_t>(options_.min_inliers))
        return std::nullopt;
    return refined;
}

std::optional<LoopCandidate> LoopCloser::detect(data::KeyframeId current_id) {
    ++since_last_;
    if (since_last_ < options_.cooldown_keyframes)
        return std::nullopt;
    auto lock = map_.lock();
    const data::Keyframe* current = map_.keyframe(current_id);
    if (current == nullptr || current->bad())
        return std::nullopt;
    const std::vector<data::KeyframeId> order = map_.keyframes_in_order();
    const auto at = std::find(order.begin(), order.end(), current_id);
    if (at == order.end())
        return std::nullopt;
    const auto index = static_cast<std::size_t>(at - order.begin());
    for (data::KeyframeId loop_id : candidates(*current, order, index)) {
        const data::Keyframe* loop = map_.keyframe(loop_id);
        const auto pairs = match_points(*current, *loop);
        // The inlier distance follows the scene's scale around the loop keyframe.
        std::vector<double> depths;
        for (data::PointId p : loop->points()) {
            if (const data::MapPoint* mp = p == data::kNone ? nullptr : map_.point(p))
                depths.push_back((loop->world_to_camera() * mp->position()).z());
        }
        if (depths.empty())
            continue;
        std::nth_element(depths.begin(), depths.begin() + static_cast<std::ptrdiff_t>(depths.size() / 2),
                         depths.end());
        const double threshold = options_.inlier_distance_fraction * depths[depths.size() / 2];
        std::vector<std::size_t> inliers;
        const auto s = estimate(pairs, threshold, &inliers);
        if (std::getenv("BLINDNAV_DEBUG_LOOPS"))
            std::fprintf(stderr, "loop? kf %llu (#%zu) vs %llu: %zu pairs, %zu inliers, dist %.3f\n",
                         static_cast<unsigned long long>(current_id), index,
                         static_cast<unsigned long long>(loop_id), pairs.size(), inliers.size(),
                         (loop->centre() - current->centre()).norm());
        if (!s)
            continue;
        // A loop correction is a small drift, not a jump across the map.
        const double angle = Eigen::AngleAxisd(s->rotation).angle() * 180 / M_PI;
        if (s->scale < 0.7 || s->scale > 1.4 || angle > 20)
            continue;
        LoopCandidate found;
        found.current = current_id;
        found.loop = loop_id;
        found.correction = *s;
        for (std::size_t k : inliers)
            found.fused.push_back(pairs[k]);
        return found;
    }
    return std::nullopt;
}

std::optional<LoopClosure> LoopCloser::close(const LoopCandidate& found) {
    auto lock = map_.lock();
    const data::Keyframe* current = map_.keyframe(found.current);
    if (current == nullptr || map_.keyframe(found.loop) == nullptr)
        return std::nullopt;  // culled meanwhile
    LoopClosure closure;
    closure.current = found.current;
    closure.loop = found.loop;
    closure.inliers = static_cast<int>(found.fused.size());
    closure.correction = found.correction;
    closure.correction_units = (found.correction.apply(current->centre()) - current->centre()).norm();
    for (data::KeyframeId id : map_.keyframes_in_order())
        closure.old_poses.emplace(id, map_.keyframe(id)->world_to_camera());
    correct(closure, found.fused);
    ++loops_;
    since_last_ = 0;
    return closure;
}

void LoopCloser::correct(const LoopClosure& closure,
                         const std::vector<std::pair<data::PointId, data::PointId>>& fused) {
    // The loop's own segment only: another one has its own coordinates (MapMerger).
    const std::vector<data::KeyframeId> order =
        map_.keyframes_in_order(map_.keyframe(closure.current)->segment());
    std::map<data::KeyframeId, std::size_t> index;
    std::vector<Sim3> before;
    for (data::KeyframeId id : order) {
        index[id] = before.size();
        before.push_back(from_pose(map_.keyframe(id)->world_to_camera()));
    }
    std::vector<optimize::PoseGraphEdge> edges;
    const auto relative = [&](std::size_t i, std::size_t j) { return before[i] * before[j].inverse(); };
    for (std::size_t k = 1; k < order.size(); ++k)
        edges.push_back({k, k - 1, relative(k, k - 1), 1.0});
    for (data::KeyframeId id : order) {
        const std::size_t i = index[id];
        for (data::KeyframeId other : map_.keyframe(id)->best_covisible(10, 100)) {
            const auto j = index.find(other);
            if (j != index.end() && j->second + 1 < i)  // each pair once; the route edge is there already
                edges.push_back({i, j->second, relative(i, j->second), 1.0});
        }
    }
    // The loop: the current keyframe as seen from the loop's side of the map.
    // Its neighbours too: each as corrected by the loop's Sim(3), against the loop keyframe and the
    // loop keyframe's own neighbours (the links the fused points will make).
    std::vector<data::KeyframeId> here = map_.keyframe(closure.current)->best_covisible(5, 30);
    here.push_back(closure.current);
    std::vector<data::KeyframeId> there = map_.keyframe(closure.loop)->best_covisible(5, 30);
    there.push_back(closure.loop);
    for (data::KeyframeId a : here) {
        const auto ia = index.find(a);
        if (ia == index.end())
            continue;
        const Sim3 corrected = before[ia->second] * closure.correction.inverse();
        for (data::KeyframeId b : there) {
            const auto ib = index.find(b);
            if (ib != index.end() && ib->second != ia->second)
                edges.push_back({ia->second, ib->second, corrected * before[ib->second].inverse(), 1.0});
        }
    }

    std::vector<Sim3> after = before;
    if (!optimize::optimize_pose_graph(after, edges, 0, 20))
        return;
    // Points move with their reference keyframe (the first that saw them, if still there).
    for (data::PointId p : map_.point_ids()) {
        data::MapPoint* mp = map_.point(p);
        if (mp == nullptr)
            continue;
        auto r = index.find(mp->first_keyframe());
        if (r == index.end() && !mp->observations().empty())
            r = index.find(mp->observations().begin()->first);
        if (r == index.end())
            continue;
        const Sim3& old_pose = before[r->second];
        const Sim3& new_pose = after[r->second];
        mp->set_position(new_pose.inverse().apply(old_pose.apply(mp->position())));
    }
    for (data::KeyframeId id : order) {
        const Sim3& s = after[index[id]];
        Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
        t.linear() = s.rotation;
        t.translation() = s.translation / s.scale;
        map_.keyframe(id)->set_world_to_camera(t);
    }
    for (const auto& [mine, theirs] : fused) {
        if (map_.point(mine) != nullptr && map_.point(theirs) != nullptr)
            map_.replace_point(mine, theirs);
    }
    for (data::KeyframeId id : order)
        map_.update_covisibility(id);
    for (data::PointId p : map_.point_ids())
        map_.update_point_appearance(p, ctx_.level_scales);
}

}  // namespace blindnav::slam
