#include "core/slam/local_mapper.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <set>

#include "core/match/matcher.hpp"
#include "core/slam/map_maintenance.hpp"
#include "core/solve/epipolar.hpp"
#include "core/solve/triangulation.hpp"

namespace blindnav::slam {
namespace {

double median_depth(const data::Map& map, const data::Keyframe& kf) {
    std::vector<double> d;
    for (data::PointId id : kf.points()) {
        if (const data::MapPoint* p = map.point(id))
            d.push_back((kf.world_to_camera() * p->position()).z());
    }
    if (d.empty())
        return 1.0;
    std::nth_element(d.begin(), d.begin() + static_cast<long>(d.size() / 2), d.end());
    return d[d.size() / 2];
}

constexpr std::size_t kLocalWindow = 12;

// A new keyframe cuts the local adjustment short (Recorder::accepts_keyframe), but only after
// this many iterations. Threaded on KITTI 07, the tracker waits for the map lock while a keyframe
// is triangulated and asks for the next keyframe as soon as the adjustment lets go of it: without
// a minimum, 27-70 % of the local adjustments stopped at their start, and the outlier test then
// culled observations on the unadjusted window. About one run in thirty, most of them under load,
// had its scale jump in the second turn (ATE 0.7-3.2 m; 6 of 178 runs, 2026-12-21; 3.77 m in a CI
// run). With two iterations: none in 62 runs under load; the cost is fewer keyframes (quiet
// machine 135 -> 118, median of 8) and a median ATE of 0.280 m against 0.264 m.
constexpr int kLocalMinIterations = 2;

}  // namespace

LocalMapper::LocalMapper(const SlamContext& context, data::Map& map, bool align_observations,
                         const LocalEyeHeightOptions& eye_height)
    : ctx_(context), map_(map), align_(align_observations), aligner_(context), eye_height_(eye_height) {}

void LocalMapper::process(data::KeyframeId id) {
    interrupt_.store(false);
    auto lock = map_.lock();
    const auto locked_at = std::chrono::steady_clock::now();
    data::Keyframe* kf = map_.keyframe(id);
    if (kf == nullptr)
        return;
    for (data::PointId p : kf->points()) {
        if (p != data::kNone)
            map_.update_point_appearance(p, ctx_.level_scales);
    }
    map_.update_covisibility(id);
    ++stats_.keyframes_processed;
    if (map_.keyframes_in_order(kf->segment()).size() < 3)
        return;  // the initial pair (of the map, or of a new segment) was adjusted already
    using clock = std::chrono::steady_clock;
    auto ms = [](clock::time_point a, clock::time_point b) {
        return std::chrono::duration<double, std::milli>(b - a).count();
    };
    const auto t0 = clock::now();
    cull_recent_points(id);
    triangulate(id);
    const auto t1 = clock::now();
    fuse_duplicates(id);
    map_.update_covisibility(id);
    if (align_)
        aligner_.align(map_, id, kf->best_covisible(kLocalWindow));
    const auto t2 = clock::now();
    double unlocked_ms = 0;
    // Local bundle adjustment. The solve runs without the map lock, so that tracking goes on; the
    // result is written back under it (points and keyframes culled meanwhile are skipped). The
    // points just triangulated stay provisional until then: tracking leaves them out. In a turn
    // (little parallax) fresh points can lie far off, and tracked against them a frame settled on a
    // wrong pose with 200-300 inliers and became a keyframe there (threaded U seed 1: a 5 cm jump,
    // three frames long; contended runs 8 of 20 over the bar, worst 0.69 %, against 1 of 20 and
    // 0.16 % with the frame refinement beside it, issue 4's note of 2026-12-22, third session).
    if (interrupt_.load()) {
        ++stats_.bundles_skipped;
    } else {
        PreparedBundle bundle = prepare_local_bundle(id);
        const int segment = kf->segment();
        const bool held = eye_height_.add_terms(map_, bundle, segment);
        stats_.bundles_held_to_height += held;
        lock.unlock();
        adjusting_.store(true);
        const auto solve_start = clock::now();
        const bool solved = solve_bundle(
            ctx_, bundle, {.iterations = 5, .stop = &interrupt_, .min_iterations = kLocalMinIterations});
        adjusting_.store(false);
        lock.lock();
        unlocked_ms = ms(solve_start, clock::now());  // with the wait for tracking to let go
        if (interrupt_.load())
            ++stats_.bundles_interrupted;
        if (solved) {
            apply_bundle(ctx_, map_, bundle);
            if (held)
                eye_height_.solved(segment, bundle);
        }
    }
    release_provisional_points();
    const auto t3 = clock::now();
    cull_keyframes(id);
    const auto t4 = clock::now();
    last_locked_ms_.store(ms(locked_at, t4) - unlocked_ms);
    stats_.triangulate_ms += ms(t0, t1);
    stats_.fuse_ms += ms(t1, t2);
    stats_.bundle_ms += ms(t2, t3);
    stats_.cull_ms += ms(t3, t4);
}

void LocalMapper::release_provisional_points() {
    for (data::PointId id : provisional_) {
        if (data::MapPoint* p = map_.point(id))
            p->set_provisional(false);
    }
    provisional_.clear();
}

void LocalMapper::cull_recent_points(data::KeyframeId current) {
    const int min_obs = 3;
    std::deque<data::PointId> keep;
    for (data::PointId id : recent_points_) {
        data::MapPoint* p = map_.point(id);
        if (p == nullptr)
            continue;
        const data::KeyframeId age = current - p->first_keyframe();
        if (p->found_ratio() < 0.25 || (age >= 2 && p->observation_count() < min_obs)) {
            map_.erase_point(id);
            ++stats_.points_culled;
        } else if (age < 3) {
            keep.push_back(id);
        }
    }
    recent_points_.swap(keep);
}

void LocalMapper::triangulate(data::KeyframeId current) {
    data::Keyframe* kf = map_.keyframe(current);
    const std::vector<data::KeyframeId> neighbours = kf->best_covisible(20);
    const Eigen::Matrix3d k = ctx_.camera.K();
    for (data::KeyframeId nid : neighbours) {
        data::Keyframe* nb = map_.keyframe(nid);
        if (nb == nullptr)
            continue;
        const double baseline = (kf->centre() - nb->centre()).norm();
        if (baseline / median_depth(map_, *nb) < 0.01)
            continue;  // too close to triangulate
        const auto pairs = match::match_for_triangulation(
            *kf, *nb, solve::fundamental_matrix(kf->world_to_camera(), nb->world_to_camera(), k),
            ctx_.level_sigma2);
        for (const auto& [i, j] : pairs) {
            const auto ui = static_cast<std::size_t>(i), uj = static_cast<std::size_t>(j);
            if (kf->point(ui) != data::kNone || nb->point(uj) != data::kNone)
                continue;
            const int l1 = kf->features().keypoints[ui].octave, l2 = nb->features().keypoints[uj].octave;
            solve::TriangulationCheck check;
            check.min_parallax_cos = 0.9998;
            check.sigma2_1 = ctx_.level_sigma2[static_cast<std::size_t>(l1)];
            check.sigma2_2 = ctx_.level_sigma2[static_cast<std::size_t>(l2)];
            const auto x = solve::triangulate_checked(ctx_.camera, kf->world_to_camera(),
                                                      nb->world_to_camera(), kf->features().undistorted[ui],
                                                      nb->features().undistorted[uj], check);
            if (!x)
                continue;
            // Scale consistency: the distance ratio must agree with the pyramid levels.
            const double d1 = (*x - kf->centre()).norm(), d2 = (*x - nb->centre()).norm();
            if (d1 <= 0 || d2 <= 0)
                continue;
            const double ratio_dist = d2 / d1;
            const double ratio_octave = ctx_.level_scales[static_cast<std::size_t>(l1)] /
                                        ctx_.level_scales[static_cast<std::size_t>(l2)];
            const double factor = 1.5 * ctx_.scale_factor;
            if (ratio_dist * factor < ratio_octave || ratio_dist > ratio_octave * factor)
                continue;
            data::MapPoint& p = map_.add_point(*x, current);
            p.set_provisional(true);
            provisional_.push_back(p.id());
            map_.associate(current, ui, p.id());
            map_.associate(nid, uj, p.id());
            map_.update_point_appearance(p.id(), ctx_.level_scales);
            recent_points_.push_back(p.id());
            ++stats_.points_created;
        }
    }
}

void LocalMapper::fuse_duplicates(data::KeyframeId current) {
    // Project the current keyframe's points into its neighbours: where a neighbour's feature already
    // has a point, keep the better observed one; where it has none, add the observation.
    data::Keyframe* kf = map_.keyframe(current);
    const std::vector<data::KeyframeId> neighbours = kf->best_covisible(20);
    const Eigen::Matrix3d k = ctx_.camera.K();
    for (data::KeyframeId nid : neighbours) {
        data::Keyframe* nb = map_.keyframe(nid);
        if (nb == nullptr)
            continue;
        for (std::size_t i = 0; i < kf->points().size(); ++i) {
            const data::PointId pid = kf->point(i);
            data::MapPoint* p = map_.point(pid);
            if (p == nullptr || p->observations().count(nid))
                continue;
            const Eigen::Vector3d pc = nb->world_to_camera() * p->position();
            if (pc.z() <= 0)
                continue;
            const Eigen::Vector3d h = k * pc;
            const Eigen::Vector2d px = h.hnormalized();
            if (px.x() < 0 || px.y() < 0 || px.x() >= ctx_.width || px.y() >= ctx_.height)
                continue;
            const double dist = (p->position() - nb->centre()).norm();
            if (dist < 0.8 * p->min_distance() || dist > 1.2 * p->max_distance())
                continue;
            const int level = p->predict_level(dist, ctx_.scale_factor, ctx_.levels());
            const double radius = 3.0 * ctx_.level_scales[static_cast<std::size_t>(level)];
            int best = 256, best_j = -1;
            for (int j : nb->grid().in_area(px.x(), px.y(), radius, std::max(0, level - 1), level + 1)) {
                const auto uj = static_cast<std::size_t>(j);
                const double e2 = (nb->features().undistorted[uj] - px).squaredNorm();
                if (e2 * (1.0 /
                          ctx_.level_sigma2[static_cast<std::size_t>(nb->features().keypoints[uj].octave)]) >
                    5.991)
                    continue;
                const int d = feature::hamming(p->descriptor(), nb->features().descriptors[uj]);
                if (d < best) {
                    best = d;
                    best_j = j;
                }
            }
            if (best_j < 0 || best > match::kThresholdLow)
                continue;
            const auto uj = static_cast<std::size_t>(best_j);
            const data::PointId other = nb->point(uj);
            if (other == data::kNone) {
                map_.associate(nid, uj, pid);
            } else if (other != pid) {
                data::MapPoint* o = map_.point(other);
                if (o == nullptr)
                    continue;
                if (o->observation_count() > p->observation_count()) {
                    map_.replace_point(pid, other);
                    map_.update_point_appearance(other, ctx_.level_scales);
                } else {
                    map_.replace_point(other, pid);
                }
            }
            if (map_.point(pid) != nullptr)
                map_.update_point_appearance(pid, ctx_.level_scales);
        }
    }
}

PreparedBundle LocalMapper::prepare_local_bundle(data::KeyframeId current) {
    data::Keyframe* kf = map_.keyframe(current);
    // The current keyframe and its strongest neighbours move; keyframes that also see their points
    // hold the solution in place.
    std::set<data::KeyframeId> active{current};
    for (data::KeyframeId nid : kf->best_covisible(kLocalWindow))
        active.insert(nid);
    // The segment's first keyframe holds its coordinates (each segment has its own).
    const auto order = map_.keyframes_in_order(kf->segment());
    return prepare_bundle(ctx_, map_, active, order.front(),
                          eye_height_.floor_beneath(map_, active, kf->segment()));
}

void LocalMapper::cull_keyframes(data::KeyframeId current) {
    data::Keyframe* kf = map_.keyframe(current);
    if (kf == nullptr)
        return;
    const auto order = map_.keyframes_in_order(kf->segment());
    for (data::KeyframeId nid : kf->best_covisible(30)) {
        if (nid == order[0] || (order.size() > 1 && nid == order[1]) || nid == current)
            continue;
        data::Keyframe* nb = map_.keyframe(nid);
        if (nb == nullptr)
            continue;
        int points = 0, redundant = 0;
        for (std::size_t i = 0; i < nb->points().size(); ++i) {
            const data::MapPoint* p = map_.point(nb->point(i));
            if (p == nullptr)
                continue;
            ++points;
            if (p->observation_count() <= 3)
                continue;
            const int level = nb->features().keypoints[i].octave;
            int others = 0;
            for (const auto& [oid, f] : p->observations()) {
                if (oid == nid)
                    continue;
                const data::Keyframe* o = map_.keyframe(oid);
                if (o != nullptr && o->features().keypoints[static_cast<std::size_t>(f)].octave <= level + 1)
                    ++others;
                if (others >= 3)
                    break;
            }
            if (others >= 3)
                ++redundant;
        }
        if (points > 0 && redundant > 0.9 * points) {
            // Anchored to the keyframe that shares most of its points (it always has one here).
            const auto best = nb->best_covisible(1);
            map_.retire_keyframe(nid, best.empty() ? current : best.front());
            ++stats_.keyframes_culled;
        }
    }
}

}  // namespace blindnav::slam
