#include "core/slam/map_merger.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>

#include "core/slam/frame.hpp"
#include "core/slam/map_tracking.hpp"

namespace blindnav::slam {

MapMerger::MapMerger(const SlamContext& context, data::Map& map, MapMergingOptions options)
    : ctx_(context), map_(map), options_(options) {}

std::vector<data::KeyframeId> MapMerger::candidates(int current_segment, const std::set<int>& ignored) {
    std::map<int, std::vector<data::KeyframeId>> by_segment;
    for (data::KeyframeId id : map_.keyframes_in_order()) {
        const data::Keyframe* kf = map_.keyframe(id);
        if (kf->segment() != current_segment && !ignored.count(kf->segment()) && !kf->bad())
            by_segment[kf->segment()].push_back(id);
    }
    std::vector<data::KeyframeId> out, older;
    for (auto& [segment, ids] : by_segment) {
        // Newest first: a walk picked up again after a blackout sees what the last keyframes saw.
        std::reverse(ids.begin(), ids.end());
        const auto recent =
            std::min<std::size_t>(ids.size(), static_cast<std::size_t>(options_.recent_candidates));
        out.insert(out.end(), ids.begin(), ids.begin() + static_cast<std::ptrdiff_t>(recent));
        older.insert(older.end(), ids.begin() + static_cast<std::ptrdiff_t>(recent), ids.end());
    }
    for (int k = 0; k < options_.rotating_candidates && !older.empty(); ++k)
        out.push_back(older[turn_++ % older.size()]);
    return out;
}

std::optional<MergeCandidate> MapMerger::detect(data::KeyframeId current_id, const std::set<int>& ignored) {
    auto lock = map_.lock();
    const data::Keyframe* current = map_.keyframe(current_id);
    if (current == nullptr || current->bad() || ignored.count(current->segment()))
        return std::nullopt;
    const std::vector<data::KeyframeId> found_in = candidates(current->segment(), ignored);
    if (found_in.empty())
        return std::nullopt;
    // The keyframe as a frame to relocalize: its features, matched afresh against each candidate.
    Frame frame;
    frame.index = current->frame_index();
    frame.features = current->features();
    index_features(frame, ctx_.width, ctx_.height);
    const bool debug = std::getenv("BLINDNAV_DEBUG_MERGES") != nullptr;
    for (data::KeyframeId candidate : found_in) {
        const auto found = relocalize_against(ctx_, map_, frame, {candidate}, options_.min_inliers);
        if (debug)
            std::fprintf(
                stderr,
                "merge? kf %llu (segment %d, frame %llu) vs %llu (segment %d, frame %llu): %s, %d matched\n",
                static_cast<unsigned long long>(current_id), current->segment(),
                static_cast<unsigned long long>(current->frame_index()),
                static_cast<unsigned long long>(candidate), map_.keyframe(candidate)->segment(),
                static_cast<unsigned long long>(map_.keyframe(candidate)->frame_index()),
                found ? "relocalized" : "not relocalized", frame.matched());
        if (!found)
            continue;
        // The found place's local map, projected at the pose found: far more of the keyframe's
        // features get a point of that segment than descriptor matching against one keyframe gives
        // (on a foreign walk 30-36, too few to share with the keyframe's own points).
        const LocalMapResult local = track_local_map(ctx_, map_, frame);
        if (debug)
            std::fprintf(stderr, "  local map: %d inliers\n", local.inliers);
        if (local.inliers < options_.min_local_inliers)
            continue;
        // The keyframe's camera is posed in both segments (its own pose, and the one just found):
        // that fixes the Sim(3) but for the scale, which is the ratio of the depths each segment
        // gives the same features. A young segment's far points have loose depths, so the
        // ratio is taken robustly, and only depths that agree with it count.
        const Eigen::Isometry3d in_found = frame.world_to_camera, in_own = current->world_to_camera();
        std::vector<std::pair<data::PointId, data::PointId>> pairs;
        std::vector<double> ratios;
        for (std::size_t j = 0; j < frame.points.size(); ++j) {
            const data::MapPoint* theirs = map_.point(frame.points[j]);
            const data::MapPoint* mine = map_.point(current->point(j));
            if (theirs == nullptr || mine == nullptr || theirs->bad() || mine->bad())
                continue;
            const double depth_theirs = (in_found * theirs->position()).z();
            const double depth_mine = (in_own * mine->position()).z();
            if (!(depth_theirs > 0) || !(depth_mine > 0))
                continue;
            pairs.emplace_back(mine->id(), theirs->id());
            ratios.push_back(depth_theirs / depth_mine);
        }
        if (static_cast<int>(pairs.size()) < options_.min_agreeing_pairs)
            continue;
        std::vector<double> sorted = ratios;
        std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2),
                         sorted.end());
        const double scale = sorted[sorted.size() / 2];
        std::vector<std::size_t> inliers;
        for (std::size_t k = 0; k < ratios.size(); ++k) {
            if (std::abs(ratios[k] / scale - 1) < options_.depth_ratio_tolerance)
                inliers.push_back(k);
        }
        const bool agreed = static_cast<int>(inliers.size()) >= options_.min_agreeing_pairs &&
                            inliers.size() >= options_.min_agreeing_share * static_cast<double>(pairs.size());
        if (debug)
            std::fprintf(stderr, "  %zu point pairs, scale %.3f, %zu agree: %s\n", pairs.size(), scale,
                         inliers.size(), agreed ? "merge" : "no merge");
        if (!agreed)
            continue;
        // x_found = R_f^T (s (R_o x_own + t_o) - t_f).
        Sim3 correction;
        correction.scale = scale;
        correction.rotation = in_found.linear().transpose() * in_own.linear();
        correction.translation =
            in_found.linear().transpose() * (scale * in_own.translation() - in_found.translation());
        MergeCandidate c;
        c.current = current_id;
        c.found = *found;
        c.from_segment = current->segment();
        c.into_segment = map_.keyframe(*found)->segment();
        c.correction = correction;
        for (std::size_t k : inliers)
            c.fused.push_back(pairs[k]);
        return c;
    }
    return std::nullopt;
}

bool MapMerger::merge(const MergeCandidate& c) {
    auto lock = map_.lock();
    const data::Keyframe* current = map_.keyframe(c.current);
    const data::Keyframe* found = map_.keyframe(c.found);
    // Culled or merged meanwhile: the next keyframe tries again.
    if (current == nullptr || found == nullptr || current->segment() != c.from_segment ||
        found->segment() != c.into_segment)
        return false;
    map_.merge_segment(c.from_segment, c.into_segment, c.correction);
    for (const auto& [mine, theirs] : c.fused) {
        if (map_.point(mine) != nullptr && map_.point(theirs) != nullptr)
            map_.replace_point(mine, theirs);
    }
    for (data::KeyframeId id : map_.keyframes_in_order(c.into_segment))
        map_.update_covisibility(id);
    for (const auto& [mine, theirs] : c.fused) {
        if (map_.point(theirs) != nullptr)
            map_.update_point_appearance(theirs, ctx_.level_scales);
    }
    return true;
}

}  // namespace blindnav::slam
