#pragma once
// A keyframe: a frame kept in the map, with its pose, features, the map point seen by each
// feature, and its covisibility (how many points it shares with each other keyframe).

#include <map>
#include <memory>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core/mat.hpp>

#include "core/common/timestamp.hpp"
#include "core/data/ids.hpp"
#include "core/feature/feature_grid.hpp"
#include "core/feature/features.hpp"

namespace blindnav::data {

class Keyframe {
  public:
    Keyframe(KeyframeId id, std::uint64_t frame_index, Timestamp stamp, feature::Features features,
             Eigen::Isometry3d world_to_camera, int width, int height);
    Keyframe(const Keyframe&) = delete;
    Keyframe& operator=(const Keyframe&) = delete;

    KeyframeId id() const { return id_; }
    std::uint64_t frame_index() const { return frame_index_; }
    Timestamp stamp() const { return stamp_; }
    const feature::Features& features() const { return features_; }
    const feature::FeatureGrid& grid() const { return grid_; }

    const Eigen::Isometry3d& world_to_camera() const { return world_to_camera_; }
    Eigen::Isometry3d camera_to_world() const { return world_to_camera_.inverse(); }
    Eigen::Vector3d centre() const { return world_to_camera_.inverse().translation(); }
    void set_world_to_camera(const Eigen::Isometry3d& t) { world_to_camera_ = t; }

    PointId point(std::size_t feature) const { return points_[feature]; }
    const std::vector<PointId>& points() const { return points_; }
    void set_point(std::size_t feature, PointId p) { points_[feature] = p; }
    int tracked_points() const;

    // Covisibility weights (shared points) to other keyframes; kept up to date by the Map.
    const std::map<KeyframeId, int>& covisibility() const { return covisibility_; }
    std::vector<KeyframeId> best_covisible(std::size_t n, int min_weight = 1) const;
    void set_covisibility(std::map<KeyframeId, int> weights) { covisibility_ = std::move(weights); }

    // The image pyramid the features were found in, kept while the local mapper may align later
    // observations to this view (see slam::ObservationAligner); released after, never saved.
    using Pyramid = std::shared_ptr<const std::vector<cv::Mat>>;
    const Pyramid& pyramid() const { return pyramid_; }
    void set_pyramid(Pyramid pyramid) { pyramid_ = std::move(pyramid); }
    // Moves features to refined positions, in the image as read (the keypoint) and as SLAM sees it
    // (undistorted, corrected for a rolling shutter); the grid is rebuilt.
    struct RefinedPosition {
        std::size_t feature;
        Eigen::Vector2d image, ideal;
    };
    void refine_positions(const std::vector<RefinedPosition>& moves);
    // The same for a camera whose image is the ideal one (no distortion, a global shutter): a
    // keypoint and its undistorted position are the same pixel.
    void refine_positions(const std::vector<std::pair<std::size_t, Eigen::Vector2d>>& moves);
    // Whether the feature was moved by refine_positions (aligned to an earlier view of its point).
    bool refined(std::size_t feature) const { return refined_[feature]; }

    // A rolling shutter's keyframe: the head's rotation rate while its rows were read (rad/s,
    // camera axes; zero for a global shutter) and its features' undistorted positions corrected
    // for it (camera/rolling_shutter.hpp); the keypoints stay where they were read. The grid is
    // rebuilt.
    const Eigen::Vector3d& angular_velocity() const { return angular_velocity_; }
    void set_readout_correction(const Eigen::Vector3d& angular_velocity,
                                std::vector<Eigen::Vector2d> corrected);

    // Keeps only the features at `keep` (ascending), with their point links; the grid is rebuilt.
    // The map renumbers the points' observations (Map::drop_unmatched_features).
    void retain_features(const std::vector<std::size_t>& keep);

    bool bad() const { return bad_; }
    void set_bad() { bad_ = true; }

    // The map segment the keyframe belongs to: a recording that loses track for good starts a new
    // segment, with its own coordinates, until it is merged into an earlier one
    // (slam::MapMerger). A finished or stored map has one segment.
    int segment() const { return segment_; }
    void set_segment(int segment) { segment_ = segment; }

  private:
    KeyframeId id_;
    std::uint64_t frame_index_;
    Timestamp stamp_;
    feature::Features features_;
    feature::FeatureGrid grid_;
    Eigen::Isometry3d world_to_camera_;
    std::vector<PointId> points_;
    std::vector<bool> refined_;  // per feature, see refined()
    Eigen::Vector3d angular_velocity_ = Eigen::Vector3d::Zero();
    std::map<KeyframeId, int> covisibility_;
    Pyramid pyramid_;
    int width_, height_;
    bool bad_ = false;
    int segment_ = 0;
};

}  // namespace blindnav::data
