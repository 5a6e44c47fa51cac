#include "core/data/map.hpp"

#include <algorithm>

namespace blindnav::data {
namespace {

// The descriptor with the least median distance to the others (the first of equals). Each
// distance is computed once.
std::size_t medoid_index(const std::vector<const feature::Descriptor*>& descs) {
    const std::size_t n = descs.size();
    std::vector<int> distance(n * n, 0);
    for (std::size_t i = 0; i < n; ++i) {
        for (std::size_t j = i + 1; j < n; ++j)
            distance[i * n + j] = distance[j * n + i] = feature::hamming(*descs[i], *descs[j]);
    }
    std::size_t best = 0;
    int best_median = 1 << 30;
    std::vector<int> row(n);
    for (std::size_t i = 0; i < n; ++i) {
        std::copy(distance.begin() + static_cast<long>(i * n),
                  distance.begin() + static_cast<long>((i + 1) * n), row.begin());
        std::nth_element(row.begin(), row.begin() + static_cast<long>(n / 2), row.end());
        if (row[n / 2] < best_median) {
            best_median = row[n / 2];
            best = i;
        }
    }
    return best;
}

}  // namespace

Keyframe& Map::add_keyframe(std::uint64_t frame_index, Timestamp stamp, feature::Features features,
                            const Eigen::Isometry3d& world_to_camera, int width, int height) {
    const KeyframeId id = next_keyframe_++;
    auto kf = std::make_unique<Keyframe>(id, frame_index, stamp, std::move(features), world_to_camera, width,
                                         height);
    Keyframe& ref = *kf;
    keyframes_.emplace(id, std::move(kf));
    order_.push_back(id);
    return ref;
}

MapPoint& Map::add_point(const Eigen::Vector3d& position, KeyframeId first_keyframe) {
    const PointId id = next_point_++;
    auto p = std::make_unique<MapPoint>(id, position, first_keyframe);
    MapPoint& ref = *p;
    points_.emplace(id, std::move(p));
    return ref;
}

Keyframe& Map::restore_keyframe(KeyframeId id, std::uint64_t frame_index, Timestamp stamp,
                                feature::Features features, const Eigen::Isometry3d& world_to_camera,
                                int width, int height) {
    auto kf = std::make_unique<Keyframe>(id, frame_index, stamp, std::move(features), world_to_camera, width,
                                         height);
    Keyframe& ref = *kf;
    keyframes_[id] = std::move(kf);
    next_keyframe_ = std::max(next_keyframe_, id + 1);
    return ref;
}

MapPoint& Map::restore_point(PointId id, const Eigen::Vector3d& position, KeyframeId first_keyframe) {
    auto p = std::make_unique<MapPoint>(id, position, first_keyframe);
    MapPoint& ref = *p;
    points_[id] = std::move(p);
    next_point_ = std::max(next_point_, id + 1);
    return ref;
}

Keyframe* Map::keyframe(KeyframeId id) {
    auto it = keyframes_.find(id);
    return it == keyframes_.end() ? nullptr : it->second.get();
}
const Keyframe* Map::keyframe(KeyframeId id) const {
    auto it = keyframes_.find(id);
    return it == keyframes_.end() ? nullptr : it->second.get();
}
MapPoint* Map::point(PointId id) {
    auto it = points_.find(id);
    return it == points_.end() ? nullptr : it->second.get();
}
const MapPoint* Map::point(PointId id) const {
    auto it = points_.find(id);
    return it == points_.end() ? nullptr : it->second.get();
}

void Map::associate(KeyframeId kf_id, std::size_t feature, PointId p_id) {
    Keyframe* kf = keyframe(kf_id);
    MapPoint* p = point(p_id);
    if (kf == nullptr || p == nullptr || feature >= kf->features().size())
        return;
    // A point is seen at most once per keyframe.
    const auto& obs = p->observations();
    if (auto it = obs.find(kf_id); it != obs.end() && it->second != static_cast<int>(feature)) {
        return;
    }
    if (const PointId old = kf->point(feature); old != kNone && old != p_id) {
        if (MapPoint* o = point(old))
            o->erase_observation(kf_id);
    }
    kf->set_point(feature, p_id);
    p->add_observation(kf_id, static_cast<int>(feature));
}

void Map::erase_observation(KeyframeId kf_id, PointId p_id) {
    MapPoint* p = point(p_id);
    Keyframe* kf = keyframe(kf_id);
    if (p == nullptr)
        return;
    if (kf != nullptr) {
        if (auto it = p->observations().find(kf_id); it != p->observations().end()) {
            kf->set_point(static_cast<std::size_t>(it->second), kNone);
        }
    }
    p->erase_observation(kf_id);
    if (p->observation_count() < 2)
        erase_point(p_id);
}

void Map::erase_point(PointId p_id) {
    MapPoint* p = point(p_id);
    if (p == nullptr)
        return;
    for (const auto& [kf_id, feature] : p->observations()) {
        if (Keyframe* kf = keyframe(kf_id);
            kf != nullptr && kf->point(static_cast<std::size_t>(feature)) == p_id) {
            kf->set_point(static_cast<std::size_t>(feature), kNone);
        }
    }
    points_.erase(p_id);
}

void Map::erase_keyframe(KeyframeId kf_id) {
    Keyframe* kf = keyframe(kf_id);
    if (kf == nullptr)
        return;
    std::vector<KeyframeId> neighbours;
    for (const auto& [other, w] : kf->covisibility())
        neighbours.push_back(other);
    for (std::size_t i = 0; i < kf->points().size(); ++i) {
        if (const PointId p = kf->point(i); p != kNone)
            erase_observation(kf_id, p);
    }
    keyframes_.erase(kf_id);
    order_.erase(std::remove(order_.begin(), order_.end(), kf_id), order_.end());
    for (KeyframeId n : neighbours) {
        if (keyframe(n) != nullptr)
            update_covisibility(n);
    }
}

void Map::retire_keyframe(KeyframeId kf_id, KeyframeId anchor_id) {
    const Keyframe* kf = keyframe(kf_id);
    const Keyframe* anchor = keyframe(anchor_id);
    if (kf != nullptr && anchor != nullptr && kf_id != anchor_id)
        retired_[kf_id] = {anchor_id, kf->world_to_camera() * anchor->world_to_camera().inverse()};
    erase_keyframe(kf_id);
}

const Keyframe* Map::resolve_retired(KeyframeId id, Eigen::Isometry3d* camera_from_live) const {
    Eigen::Isometry3d camera_from_current = Eigen::Isometry3d::Identity();
    // Each step goes to a keyframe that existed when the last one was retired, so the chain ends;
    // the bound only guards against a broken table.
    for (std::size_t step = 0; step <= retired_.size(); ++step) {
        if (const Keyframe* kf = keyframe(id)) {
            if (camera_from_live != nullptr)
                *camera_from_live = camera_from_current;
            return kf;
        }
        const auto r = retired_.find(id);
        if (r == retired_.end())
            return nullptr;
        camera_from_current = camera_from_current * r->second.camera_from_anchor;
        id = r->second.anchor;
    }
    return nullptr;
}

std::optional<Eigen::Isometry3d> Map::keyframe_pose(KeyframeId id) const {
    Eigen::Isometry3d camera_from_live;
    if (const Keyframe* kf = resolve_retired(id, &camera_from_live))
        return camera_from_live * kf->world_to_camera();
    return std::nullopt;
}

void Map::replace_point(PointId from, PointId to) {
    MapPoint* a = point(from);
    MapPoint* b = point(to);
    if (a == nullptr || b == nullptr || from == to)
        return;
    const auto observations = a->observations();
    for (const auto& [kf_id, feature] : observations) {
        Keyframe* kf = keyframe(kf_id);
        if (kf == nullptr)
            continue;
        if (b->observations().count(kf_id) == 0) {
            kf->set_point(static_cast<std::size_t>(feature), to);
            b->add_observation(kf_id, feature);
        } else {
            kf->set_point(static_cast<std::size_t>(feature), kNone);
        }
    }
    b->increase_visible(a->visible());
    b->increase_found(a->found());
    points_.erase(from);
}

void Map::update_point_appearance(PointId p_id, const std::vector<double>& level_scales) {
    MapPoint* p = point(p_id);
    if (p == nullptr || p->observations().empty())
        return;
    const bool medoid_wanted = !p->medoid_current();
    std::vector<const feature::Descriptor*> descs;
    Eigen::Vector3d normal = Eigen::Vector3d::Zero();
    const Keyframe* reference = keyframe(p->first_keyframe());
    int reference_feature = -1;
    for (const auto& [kf_id, f] : p->observations()) {
        const Keyframe* kf = keyframe(kf_id);
        if (kf == nullptr)
            continue;
        descs.push_back(&kf->features().descriptors[static_cast<std::size_t>(f)]);
        normal += (p->position() - kf->centre()).normalized();
        if (reference == nullptr)
            reference = kf;
        if (kf == reference)
            reference_feature = f;
    }
    if (descs.empty())
        return;
    if (medoid_wanted)
        p->set_medoid_descriptor(*descs[medoid_index(descs)]);
    p->set_normal(normal.normalized());
    if (reference != nullptr && reference_feature >= 0) {
        const double dist = (p->position() - reference->centre()).norm();
        const int level = reference->features().keypoints[static_cast<std::size_t>(reference_feature)].octave;
        const double level_scale = level_scales[static_cast<std::size_t>(level)];
        // Recognizable from max/scale^(levels-1) to max, where max = distance * scale^level.
        p->set_distance_range(dist * level_scale / level_scales.back(), dist * level_scale);
    }
}

void Map::update_covisibility(KeyframeId kf_id) {
    Keyframe* kf = keyframe(kf_id);
    if (kf == nullptr)
        return;
    std::map<KeyframeId, int> counts;
    for (PointId p_id : kf->points()) {
        if (p_id == kNone)
            continue;
        const MapPoint* p = point(p_id);
        if (p == nullptr)
            continue;
        for (const auto& [other, f] : p->observations()) {
            if (other != kf_id)
                ++counts[other];
        }
    }
    // Keep links of at least 15 shared points; if none, the strongest one (ORB-SLAM's rule).
    std::map<KeyframeId, int> kept;
    KeyframeId strongest = kNone;
    int strongest_w = 0;
    for (const auto& [other, w] : counts) {
        if (w > strongest_w) {
            strongest_w = w;
            strongest = other;
        }
        if (w >= 15)
            kept[other] = w;
    }
    if (kept.empty() && strongest != kNone)
        kept[strongest] = strongest_w;
    // Drop links that no longer hold, on the other side too.
    for (const auto& [other, w] : kf->covisibility()) {
        if (kept.count(other) == 0) {
            if (Keyframe* o = keyframe(other)) {
                auto c = o->covisibility();
                c.erase(kf_id);
                o->set_covisibility(std::move(c));
            }
        }
    }
    for (const auto& [other, w] : kept) {
        if (Keyframe* o = keyframe(other)) {
            auto c = o->covisibility();
            c[kf_id] = w;
            o->set_covisibility(std::move(c));
        }
    }
    kf->set_covisibility(std::move(kept));
}

void Map::drop_unmatched_features() {
    for (auto& [kf_id, kf] : keyframes_) {
        std::vector<std::size_t> keep;
        for (std::size_t i = 0; i < kf->points().size(); ++i) {
            if (kf->point(i) != kNone)
                keep.push_back(i);
        }
        for (std::size_t n = 0; n < keep.size(); ++n) {
            if (MapPoint* p = point(kf->point(keep[n])))
                p->add_observation(kf_id, static_cast<int>(n));
        }
        kf->retain_features(keep);
    }
}

std::vector<KeyframeId> Map::keyframes_in_order() const {
    return order_;
}

std::vector<KeyframeId> Map::keyframes_in_order(int segment) const {
    std::vector<KeyframeId> out;
    for (KeyframeId id : keyframes_in_order()) {
        if (const Keyframe* kf = keyframe(id); kf != nullptr && kf->segment() == segment)
            out.push_back(id);
    }
    return out;
}

void Map::merge_segment(int from, int into, const Sim3& s) {
    const std::vector<KeyframeId> moving = keyframes_in_order(from);
    // Retired keyframes whose chain ends in the moving segment take its new scale.
    for (auto& [id, r] : retired_) {
        if (const Keyframe* kf = resolve_retired(id, nullptr); kf != nullptr && kf->segment() == from)
            r.camera_from_anchor.translation() *= s.scale;
    }
    std::vector<PointId> points;
    for (KeyframeId id : moving) {
        for (PointId p : keyframe(id)->points()) {
            if (p != kNone && point(p) != nullptr)
                points.push_back(p);
        }
    }
    std::sort(points.begin(), points.end());
    points.erase(std::unique(points.begin(), points.end()), points.end());
    for (PointId p : points)
        point(p)->set_position(s.apply(point(p)->position()));
    for (KeyframeId id : moving) {
        Keyframe* kf = keyframe(id);
        kf->set_world_to_camera(carried_world_to_camera(kf->world_to_camera(), s));
        kf->set_segment(into);
    }
}

void Map::erase_segment(int segment) {
    for (KeyframeId id : keyframes_in_order(segment))
        erase_keyframe(id);
}

std::vector<PointId> Map::point_ids() const {
    std::vector<PointId> out;
    out.reserve(points_.size());
    for (const auto& [id, p] : points_)
        out.push_back(id);
    std::sort(out.begin(), out.end());
    return out;
}

}  // namespace blindnav::data
