#pragma once
// Bundle adjustment of keyframe poses and point positions (local or global), robust (Huber), with
// chosen keyframes held fixed; observations left with a large error are reported as outliers.

#include <atomic>
#include <optional>
#include <vector>

#include <Eigen/Geometry>

#include "core/camera/pinhole_camera.hpp"

namespace blindnav::optimize {

struct BaCamera {
    Eigen::Isometry3d world_to_camera = Eigen::Isometry3d::Identity();
    bool fixed = false;
};

struct BaObservation {
    std::size_t camera = 0, point = 0;
    Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
    double information = 1.0;  // 1 / sigma^2 of this observation: what the outlier test uses
    bool outlier = false;      // output
    // The part of that information the cost counts: near-identical views of a point share one view's
    // (their errors are alike; see slam::SlamContext::shared_view_deg). Last, so that an initializer
    // written before it existed still means what it did.
    double share = 1.0;
};

// A camera stands `height` above a floor point it sees beneath it (see eye_height_cost.hpp).
struct BaHeight {
    std::size_t camera = 0, point = 0;
    double share = 1.0;  // of one term's cost: a camera's floor points share one camera's weight
};

// One height over the floor for every camera of the problem, solved with it: a walker's eye stays
// at one height, so a map whose scale drifts pays for it.
struct BaFloor {
    Eigen::Vector3d up = Eigen::Vector3d::UnitY();  // the floor's normal, fixed
    double height = 0;                              // start, and the solution
    double sigma = 0.02;                            // of one camera's height, a share of it
    // > 0: the shared height is held near its start at this sigma (a share of it), as one more
    // term. A local adjustment's window is held at the height the route had before it, so a
    // scale that jumps within the window pays for it even where no fixed keyframe has a floor.
    double prior_sigma = 0;
    std::vector<BaHeight> terms;
};

struct BaProblem {
    std::vector<BaCamera> cameras;
    std::vector<Eigen::Vector3d> points;
    std::vector<BaObservation> observations;
    std::optional<BaFloor> floor;  // none: reprojections only
};

struct BaOptions {
    int iterations = 10;
    bool robust = true;
    // When set (by another thread), the solve stops after its current iteration and keeps what it
    // reached: a new keyframe is waiting, and a late adjustment is worth less than a timely keyframe.
    const std::atomic<bool>* stop = nullptr;
    // A stop asked is honoured only after this many iterations. Without it a stop asked before the
    // solve (or during its first evaluation) leaves the start untouched, yet the outlier test still
    // runs on that unadjusted start and removes observations.
    int min_iterations = 0;
};

// `camera` is the ideal pinhole (observations are undistorted). Optimizes in place. Returns false when the
// solver failed (the input is then left unchanged).
bool bundle_adjust(const camera::PinholeCamera& camera, BaProblem& problem, const BaOptions& options = {});

}  // namespace blindnav::optimize
