#pragma once
// The map: owner of all keyframes and map points, and keeper of the links between them
// (observations, covisibility). One mutex guards it: the tracking thread reads under it, local
// mapping and loop closing write under it.

#include <memory>
#include <mutex>
#include <optional>
#include <unordered_map>
#include <vector>

#include <absl/container/flat_hash_map.h>

#include "core/common/sim3.hpp"
#include "core/data/keyframe.hpp"
#include "core/data/map_point.hpp"

namespace blindnav::data {

class Map {
  public:
    std::unique_lock<std::mutex> lock() const { return std::unique_lock<std::mutex>(mutex_); }

    Keyframe& add_keyframe(std::uint64_t frame_index, Timestamp stamp, feature::Features features,
                           const Eigen::Isometry3d& world_to_camera, int width, int height);
    MapPoint& add_point(const Eigen::Vector3d& position, KeyframeId first_keyframe);

    // Re-creating a stored map: objects keep their ids (which must be unused); the links are set
    // by the loader, which validates them first.
    Keyframe& restore_keyframe(KeyframeId id, std::uint64_t frame_index, Timestamp stamp,
                               feature::Features features, const Eigen::Isometry3d& world_to_camera,
                               int width, int height);
    MapPoint& restore_point(PointId id, const Eigen::Vector3d& position, KeyframeId first_keyframe);
    void restore_order(std::vector<KeyframeId> order) { order_ = std::move(order); }

    Keyframe* keyframe(KeyframeId id);
    const Keyframe* keyframe(KeyframeId id) const;
    MapPoint* point(PointId id);
    const MapPoint* point(PointId id) const;

    // Links feature `feature` of `kf` to point `p` (both ways).
    void associate(KeyframeId kf, std::size_t feature, PointId p);
    // Unlinks one observation; a point left with fewer than 2 observations is erased.
    void erase_observation(KeyframeId kf, PointId p);
    void erase_point(PointId p);
    void erase_keyframe(KeyframeId kf);
    // Culls a redundant keyframe (erase_keyframe) and keeps its pose relative to `anchor`, a
    // keyframe that stays: frames that were tracked against it are then placed through the anchor
    // (as ORB-SLAM's spanning tree does), wherever adjustments move the anchor afterwards. Without
    // it they kept their pose at tracking time, before later adjustments: KITTI 07 recorded
    // threaded showed single frames 1-1.5 m off the path. Not stored in map files: only the
    // recording's trajectory needs it.
    void retire_keyframe(KeyframeId kf, KeyframeId anchor);
    // World-to-camera of a keyframe, or of a retired one through its anchors; nullopt for one that
    // is neither (never made, or erased without an anchor).
    std::optional<Eigen::Isometry3d> keyframe_pose(KeyframeId kf) const;
    // Replaces point `from` by `to` in every keyframe that observes it.
    void replace_point(PointId from, PointId to);

    // The descriptor closest (median Hamming) to all of the point's observations, its mean viewing
    // direction and the distance range in which ORB can find it. The descriptor is recomputed only
    // when the observations changed since it was last (MapPoint::medoid_current).
    void update_point_appearance(PointId p, const std::vector<double>& level_scales);
    // Shared-point counts between `kf` and every other keyframe, both ways.
    void update_covisibility(KeyframeId kf);

    // When recording ends: features that never became map points are only needed to triangulate
    // new points, never to localize; dropping them shrinks the map file about threefold.
    void drop_unmatched_features();

    std::size_t keyframe_count() const { return keyframes_.size(); }
    std::size_t point_count() const { return points_.size(); }
    // Keyframes in the order they were recorded (the route), culled ones left out.
    std::vector<KeyframeId> keyframes_in_order() const;
    // The same, of one segment only (Keyframe::segment).
    std::vector<KeyframeId> keyframes_in_order(int segment) const;
    // Carries segment `from` into the coordinates of segment `into` (x_into = s(x_from)): its
    // keyframes, the points they see and the keyframes retired into them (whose relative poses
    // take the new scale); they belong to `into` afterwards. Segments share no point before.
    void merge_segment(int from, int into, const Sim3& s);
    // Erases every keyframe of the segment and the points only they saw.
    void erase_segment(int segment);
    std::vector<PointId> point_ids() const;

  private:
    mutable std::mutex mutex_;
    // Abseil's open-addressing tables rather than std::unordered_map: tracking the local map looks
    // up tens of thousands of points per frame, and a lookup here is one probe of a flat array.
    // Measured (BM_LocalizeFrame, 3 alternating runs): 17.7 / 20.3 / 22.0 -> 14.4 / 15.3 / 17.8 ms,
    // with the same results (KITTI 07's trajectory identical byte for byte). Nothing iterates
    // these tables in an order that matters: point_ids() sorts.
    absl::flat_hash_map<KeyframeId, std::unique_ptr<Keyframe>> keyframes_;
    absl::flat_hash_map<PointId, std::unique_ptr<MapPoint>> points_;
    std::vector<KeyframeId> order_;
    struct Retired {
        KeyframeId anchor;
        Eigen::Isometry3d camera_from_anchor;
    };
    std::unordered_map<KeyframeId, Retired> retired_;
    // The live keyframe a retired one's chain of anchors ends in (the keyframe itself when live),
    // with the pose of `id`'s camera relative to it; null when the chain ends in an erased one.
    const Keyframe* resolve_retired(KeyframeId id, Eigen::Isometry3d* camera_from_live) const;
    KeyframeId next_keyframe_ = 0;
    PointId next_point_ = 0;
};

}  // namespace blindnav::data
