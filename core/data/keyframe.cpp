#include "core/data/keyframe.hpp"

#include <algorithm>
#include <stdexcept>

namespace blindnav::data {

Keyframe::Keyframe(KeyframeId id, std::uint64_t frame_index, Timestamp stamp, feature::Features features,
                   Eigen::Isometry3d world_to_camera, int width, int height)
    : id_(id),
      frame_index_(frame_index),
      stamp_(stamp),
      features_(std::move(features)),
      world_to_camera_(world_to_camera),
      points_(features_.size(), kNone),
      refined_(features_.size(), false),
      width_(width),
      height_(height) {
    // A programming error, not bad input: the feature arrays are filled together.
    if (features_.undistorted.size() != features_.size() ||
        features_.descriptors.size() != features_.size()) {
        throw std::logic_error(
            "keyframe features: keypoints, undistorted positions and descriptors differ in number");
    }
    grid_ = feature::FeatureGrid(features_, width, height);
}

void Keyframe::refine_positions(const std::vector<std::pair<std::size_t, Eigen::Vector2d>>& moves) {
    std::vector<RefinedPosition> both;
    both.reserve(moves.size());
    for (const auto& [i, px] : moves)
        both.push_back({i, px, px});
    refine_positions(both);
}

void Keyframe::refine_positions(const std::vector<RefinedPosition>& moves) {
    if (moves.empty())
        return;
    for (const RefinedPosition& m : moves) {
        features_.undistorted.at(m.feature) = m.ideal;
        features_.keypoints.at(m.feature).pt =
            cv::Point2f(static_cast<float>(m.image.x()), static_cast<float>(m.image.y()));
        refined_.at(m.feature) = true;
    }
    grid_ = feature::FeatureGrid(features_, width_, height_);
}

void Keyframe::set_readout_correction(const Eigen::Vector3d& angular_velocity,
                                      std::vector<Eigen::Vector2d> corrected) {
    if (corrected.size() != features_.size())
        throw std::logic_error("keyframe readout correction: one position per feature expected");
    angular_velocity_ = angular_velocity;
    features_.undistorted = std::move(corrected);
    grid_ = feature::FeatureGrid(features_, width_, height_);
}

void Keyframe::retain_features(const std::vector<std::size_t>& keep) {
    feature::Features kept;
    std::vector<PointId> points;
    std::vector<bool> refined;
    kept.keypoints.reserve(keep.size());
    kept.undistorted.reserve(keep.size());
    kept.descriptors.reserve(keep.size());
    for (std::size_t i : keep) {
        kept.keypoints.push_back(features_.keypoints[i]);
        kept.undistorted.push_back(features_.undistorted[i]);
        kept.descriptors.push_back(features_.descriptors[i]);
        points.push_back(points_[i]);
        refined.push_back(refined_[i]);
    }
    features_ = std::move(kept);
    points_ = std::move(points);
    refined_ = std::move(refined);
    grid_ = feature::FeatureGrid(features_, width_, height_);
}

int Keyframe::tracked_points() const {
    return static_cast<int>(
        std::count_if(points_.begin(), points_.end(), [](PointId p) { return p != kNone; }));
}

std::vector<KeyframeId> Keyframe::best_covisible(std::size_t n, int min_weight) const {
    std::vector<std::pair<int, KeyframeId>> ranked;
    for (const auto& [id, w] : covisibility_) {
        if (w >= min_weight)
            ranked.emplace_back(w, id);
    }
    std::sort(ranked.begin(), ranked.end(), [](const auto& a, const auto& b) {
        return a.first > b.first || (a.first == b.first && a.second < b.second);
    });
    std::vector<KeyframeId> out;
    for (std::size_t i = 0; i < ranked.size() && i < n; ++i)
        out.push_back(ranked[i].second);
    return out;
}

}  // namespace blindnav::data
