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
    // And at least this share of the rolling shutter's skew that was corrected (readout_skew_deg):
    // the rate the correction used is measured from the frames themselves and is off by a share of
    // itself, and the skew left over passes for parallax. On the realistic preset's turn on the
    // spot (seeds 1-6, five routes, 2026-12-25) 20 of the 40 maps made were made from a pure
    // rotation: at 70-90 deg/s (2.1-2.7 deg of skew over its 30 ms readout) the matches missed a
    // rotation by 1.8-3.8 px, 8-16 % of the skew, and 8 of the 14 routes so started ended over the
    // 0.3 % bar (5 of the other 16). 30 % is twice the worst miss seen.
    double min_skew_residual_share = 0.3;
    // The skew a rolling shutter's correction took out of the faster-turning of the two frames:
    // its rotation rate times the readout time, in degrees (0 for a global shutter).
    double readout_skew_deg = 0;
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
