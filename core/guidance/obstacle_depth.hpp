#pragma once
// Where a detected obstacle is, from the features inside its box seen from two places: the frame
// the detector ran on and one taken a few steps earlier, both with localized poses, make a stereo
// pair whose baseline is the user's own walk. The box-foot method (obstacle_distance.hpp) needs the
// obstacle's foot on the floor and in view; this needs only some texture on the obstacle. Features
// of what is behind it also fall in the box, so the obstacle is taken at the near end of the
// triangulated depths (a low quantile of those that other points agree with: robust to stray near
// matches, unlike the nearest point).

#include <optional>

#include <Eigen/Geometry>

#include "core/camera/pinhole_camera.hpp"
#include "core/feature/features.hpp"
#include "core/guidance/obstacle_distance.hpp"

namespace blindnav::guidance {

struct PosedFeatures {
    Eigen::Isometry3d camera_to_world = Eigen::Isometry3d::Identity();  // map frame
    const feature::Features* features = nullptr;
};

struct FeatureDepthOptions {
    double box_margin = 0.1;       // share of the box's width/height ignored at each side (background)
    int max_hamming = 50;          // descriptor distance of a match
    double ratio = 0.85;           // best to second best (distinct matches only)
    double max_epipolar_px = 2.0;  // distance of the match from the epipolar line
    int min_points = 6;
    // The depth taken: this quantile of the depths that at least min_neighbours others agree with,
    // within the relative window (at least half of min_points must remain).
    double near_quantile = 0.3;
    int min_neighbours = 2;
    double depth_window = 0.15;
};

struct FeatureDepth {
    Eigen::Vector3d point = Eigen::Vector3d::Zero();  // map frame: the chosen point (its distance)
    Eigen::Vector3d bearing =
        Eigen::Vector3d::UnitZ();  // map frame: unit ray of the box centre (its direction)
    int points = 0;                // triangulated inside the box
};

// `camera` is the ideal pinhole of the undistorted feature coordinates; `box` is in the detector's
// (distorted) image, like the keypoints. Nothing when too few features triangulate.
std::optional<FeatureDepth> obstacle_from_features(const camera::PinholeCamera& camera,
                                                   const PosedFeatures& now, const PosedFeatures& before,
                                                   const ImageBox& box,
                                                   const FeatureDepthOptions& options = {});

}  // namespace blindnav::guidance
