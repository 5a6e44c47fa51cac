#pragma once
// Monocular initialization from two frames, as ORB-SLAM does it: fit a homography (planar scene or
// pure rotation) and a fundamental matrix (general scene) in parallel, pick the model that explains
// the matches better, recover the relative pose from it, triangulate, and accept only with enough
// well-triangulated points and enough parallax. A pure rotation has no parallax and is refused:
// the caller waits for the walker to move.

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "core/camera/pinhole_camera.hpp"
#include "core/feature/features.hpp"

namespace blindnav::solve {

struct TwoViewResult {
    Eigen::Isometry3d camera2_from_camera1 = Eigen::Isometry3d::Identity();  // |t| = 1
    std::vector<std::pair<int, int>> pairs;  // (feature in 1, feature in 2) of the triangulated points
    std::vector<Eigen::Vector3d> points;     // in camera 1's frame
    std::string model;                       // "homography" or "fundamental"
    double parallax_deg = 0;
};

struct TwoViewOptions {
    int min_matches = 100;
    int min_triangulated = 50;
    double min_parallax_deg = 1.0;
};

// `camera` is the ideal pinhole; `matches12[i]` is the feature of image 2 matched to feature i of
// image 1, or -1. On failure returns nothing and says why in `reason`.
std::optional<TwoViewResult> initialize_two_view(const camera::PinholeCamera& camera,
                                                 const feature::Features& f1, const feature::Features& f2,
                                                 const std::vector<int>& matches12,
                                                 const TwoViewOptions& options, std::string* reason);

}  // namespace blindnav::solve
