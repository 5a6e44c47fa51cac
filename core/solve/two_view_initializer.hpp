#pragma once
// Monocular initialization from two frames, as ORB-SLAM does it: fit a homography (planar scene or
// pure rotation) and a fundamental matrix (general scene) in parallel, pick the model that explains
// the matches better, recover the relative pose from it, triangulate, and accept only with enough
// well-triangulated points and enough parallax. A pure rotation has no parallax and is refused,
// and so is a pair whose matches a pure rotation nearly explains, whatever pose a model's
// decomposition makes up for it (rotation_residual_px): the caller waits for the walker to move.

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
    // The matches' median distance from the best pure rotation between the views (degrees): below
    // it the translation cannot be told, whichever model fits. A walker standing still shows
    // 0.06-0.09 deg (head sway and matching noise, on four foreign walks).
    double min_rotation_residual_deg = 0.2;
};

// The pure rotation that best explains the pairs (camera 2 from camera 1: bearings of image 1 to
// those of image 2), fitted robustly, and the median distance (pixels, at the camera's focal
// length) of x2 from x1 carried by it.
struct RotationFit {
    Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
    double median_residual_px = 0;
};
RotationFit fit_rotation(const camera::PinholeCamera& camera, const std::vector<Eigen::Vector2d>& x1,
                         const std::vector<Eigen::Vector2d>& x2);
// fit_rotation's residual: how much the camera's move, not its turn, shows.
double rotation_residual_px(const camera::PinholeCamera& camera, const std::vector<Eigen::Vector2d>& x1,
                            const std::vector<Eigen::Vector2d>& x2);

// `camera` is the ideal pinhole; `matches12[i]` is the feature of image 2 matched to feature i of
// image 1, or -1. On failure returns nothing and says why in `reason`.
std::optional<TwoViewResult> initialize_two_view(const camera::PinholeCamera& camera,
                                                 const feature::Features& f1, const feature::Features& f2,
                                                 const std::vector<int>& matches12,
                                                 const TwoViewOptions& options, std::string* reason);

}  // namespace blindnav::solve
