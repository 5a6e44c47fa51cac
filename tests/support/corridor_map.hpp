#pragma once
// A corridor route map with exact geometry (no SLAM): keyframes every 0.25 m along a path at eye
// height, far more points on the walls than on the floor (as in the SLAM maps of the sim routes),
// seen through an arbitrary similarity (a monocular map's frame), with a scale drift, a lowered
// last quarter or a gap (a second map segment) when asked. The floor fit's and the eye height's
// tests use it.

#include <algorithm>
#include <cmath>
#include <random>
#include <utility>
#include <vector>

#include "core/common/sim3.hpp"
#include "core/data/map.hpp"
#include "core/feature/features.hpp"
#include "core/geometry/ground_plane.hpp"
#include "core/geometry/polyline.hpp"

namespace blindnav::test {

inline constexpr double kEyeHeight = 1.6;
inline constexpr double kHalfWidth = 1.0;

struct CorridorSpec {
    std::vector<Eigen::Vector2d> path;
    int floor_points = 400;
    int wall_points = 8000;
    double second_half_scale = 1.0;    // the map's scale after half the route, against the first half
    double last_quarter_drop = 0;      // metres: the map's last quarter lies this much lower
    bool keyframes_see_ahead = false;  // link the points 2.7-6 m ahead to each keyframe
    // A recording whose tracking was lost for good between these arc lengths (metres; equal: none):
    // no keyframe there, and the keyframes after it are a second map segment, with coordinates
    // and a scale of their own (second_segment_to_map), as a segment that never met the first.
    double gap_from = 0, gap_to = 0;
};

// World (y up, metres) into the map frame: scale 1/3.7, an arbitrary rotation and offset.
inline Sim3 world_to_map() {
    Sim3 t;
    t.scale = 1 / 3.7;
    t.rotation = Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.3, -1, 0.5).normalized()).toRotationMatrix();
    t.translation = Eigen::Vector3d(2, -5, 1);
    return t;
}

// The second segment's map frame: another scale, rotation and offset.
inline Sim3 second_segment_to_map() {
    Sim3 t;
    t.scale = 1 / 1.9;
    t.rotation = Eigen::AngleAxisd(-1.9, Eigen::Vector3d(-0.2, 1, 0.4).normalized()).toRotationMatrix();
    t.translation = Eigen::Vector3d(-7, 3, 0.5);
    return t;
}

class Corridor {
  public:
    explicit Corridor(const CorridorSpec& spec) : spec_(spec), path_(spec.path) {
        std::mt19937 rng(7);
        std::uniform_real_distribution<double> along(0, path_.length()), across(-kHalfWidth, kHalfWidth);
        std::uniform_real_distribution<double> height(0, 2.5);
        std::normal_distribution<double> noise(0, 0.01);
        std::vector<std::pair<double, Eigen::Vector3d>> points;  // arc length, world position
        // The first camera sees the floor from 2.7 m on (looking 8 degrees down, 45 degrees field).
        std::uniform_real_distribution<double> floor_along(2.7, path_.length());
        for (int i = 0; i < spec.floor_points; ++i) {
            const double s = floor_along(rng);
            const Eigen::Vector2d g =
                path_.point_at(s) + across(rng) * geometry::right_of(path_.direction_at(s));
            points.emplace_back(s, geometry::from_ground(g, noise(rng)));
        }
        for (int i = 0; i < spec.wall_points; ++i) {
            const double s = along(rng), side = (i % 2 == 0 ? 1 : -1) * kHalfWidth + noise(rng);
            const Eigen::Vector2d g = path_.point_at(s) + side * geometry::right_of(path_.direction_at(s));
            points.emplace_back(s, geometry::from_ground(g, height(rng)));
        }
        // Keyframes every 0.25 m; each sees the points 2.7-6 m ahead of it along the path.
        std::vector<std::vector<std::pair<std::size_t, std::size_t>>> sightings(
            points.size());  // keyframe, feature
        for (double s = 0; s <= path_.length(); s += 0.25) {
            if (s >= spec.gap_from && s < spec.gap_to)
                continue;  // tracking lost: no keyframe
            const Eigen::Vector2d g = path_.point_at(s), d = path_.direction_at(s);
            const double pitch = -8 * M_PI / 180;
            const Eigen::Vector3d forward(d.x() * std::cos(pitch), std::sin(pitch), d.y() * std::cos(pitch));
            Eigen::Isometry3d camera_to_world = Eigen::Isometry3d::Identity();
            camera_to_world.linear() = geometry::look_rotation(forward);
            camera_to_world.translation() = geometry::from_ground(g, kEyeHeight);
            feature::Features features;
            for (std::size_t i = 0; i < points.size(); ++i) {
                if (points[i].first > s + 2.7 && points[i].first < s + 6.0) {
                    sightings[i].emplace_back(keyframes_.size(), features.size());
                    features.keypoints.emplace_back();
                    features.undistorted.emplace_back(Eigen::Vector2d::Zero());
                    features.descriptors.emplace_back();
                }
            }
            add_keyframe(s, camera_to_world, std::move(features));
        }
        for (std::size_t i = 0; i < points.size(); ++i) {
            const data::PointId id = add_point(points[i].first, points[i].second);
            if (i < static_cast<std::size_t>(spec.floor_points))
                floor_ids_.push_back(id);
            if (spec.keyframes_see_ahead) {
                for (const auto& [k, feature] : sightings[i])
                    map_.associate(keyframes_[k], feature, id);
            }
        }
    }

    const data::Map& map() const { return map_; }
    bool is_floor(data::PointId id) const {
        return std::find(floor_ids_.begin(), floor_ids_.end(), id) != floor_ids_.end();
    }
    // The keyframes in the order walked, and where along the path each stands (metres).
    const std::vector<data::KeyframeId>& keyframes() const { return keyframes_; }
    double arc_length_of(std::size_t k) const { return keyframe_s_[k]; }
    double length() const { return path_.length(); }
    // Metres per map unit where the route has the first half's scale.
    static double true_scale() { return 1 / world_to_map().scale; }
    // The map's "up", which the fit should find.
    static Eigen::Vector3d true_up() { return world_to_map().rotation * Eigen::Vector3d::UnitY(); }
    // Metres per map unit in the second segment.
    static double second_segment_scale() { return 1 / second_segment_to_map().scale; }
    // Seconds of the recording per metre walked (a keyframe every 0.25 m, 8 frames at 30 fps).
    static double seconds_per_metre() { return 4 * 8 / 30.0; }

  private:
    // A drifting map: past half the route, everything shrinks about the half-way point.
    Eigen::Vector3d to_map(double s, const Eigen::Vector3d& world) const {
        Eigen::Vector3d p = world;
        if (s > 0.75 * path_.length())
            p.y() -= spec_.last_quarter_drop;
        if (s > path_.length() / 2) {
            const Eigen::Vector3d centre = geometry::from_ground(path_.point_at(path_.length() / 2), 0);
            p = centre + spec_.second_half_scale * (world - centre);
        }
        return world_to_map().apply(p);
    }
    bool after_gap(double s) const { return spec_.gap_to > spec_.gap_from && s >= spec_.gap_to; }
    // Into the second segment's frame: from the first map frame's world, as if the same walk.
    static Eigen::Vector3d second_segment(const Eigen::Vector3d& in_first_map) {
        return second_segment_to_map().apply(world_to_map().inverse().apply(in_first_map));
    }
    void add_keyframe(double s, const Eigen::Isometry3d& camera_to_world, feature::Features features) {
        const bool second = after_gap(s);
        const Sim3 t = second ? second_segment_to_map() : world_to_map();
        Eigen::Isometry3d in_map = Eigen::Isometry3d::Identity();
        in_map.linear() = t.rotation * camera_to_world.linear();
        in_map.translation() = to_map(s, camera_to_world.translation());
        if (second)
            in_map.translation() = second_segment(in_map.translation());
        const double stamp = (s / 0.25) * 8 / 30.0;  // the walk's clock runs on through the gap
        data::Keyframe& kf = map_.add_keyframe(frames_, Timestamp::from_seconds(stamp), std::move(features),
                                               in_map.inverse(), 640, 480);
        kf.set_segment(second ? 1 : 0);
        keyframes_.push_back(kf.id());
        keyframe_s_.push_back(s);
        frames_ += 8;
    }
    // Mapped by the keyframe 3 m before it, as a camera looking down the path first sees the floor
    // (the last one before, where that fell in a gap), and in that keyframe's segment.
    data::PointId add_point(double s, const Eigen::Vector3d& world) {
        std::size_t k = 0;
        while (k + 1 < keyframe_s_.size() && keyframe_s_[k + 1] <= std::max(0.0, s - 3.0))
            ++k;
        Eigen::Vector3d p = to_map(s, world);
        if (after_gap(keyframe_s_[k]))
            p = second_segment(p);
        return map_.add_point(p, keyframes_[k]).id();
    }

    CorridorSpec spec_;
    geometry::Polyline2d path_;
    data::Map map_;
    std::vector<data::KeyframeId> keyframes_;
    std::vector<double> keyframe_s_;  // arc length of each
    std::vector<data::PointId> floor_ids_;
    std::uint64_t frames_ = 0;
};

}  // namespace blindnav::test
