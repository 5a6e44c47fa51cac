#pragma once
// Sub-pixel alignment of a feature to an earlier view of the same map point. FAST corners are
// found again a pixel or so away from where the same texture lay in an earlier view, and those
// errors are correlated along a point's track and across a frame: they bend monocular maps in the
// turns (issue 4's notes of 2026-12-17). Aligning the patch around a keyframe's observation to the
// patch of an earlier view makes the observations agree with each other instead.
//
// The reference patch is mapped into the current pyramid level through an affine map (from the
// relative pose and the point's depth), then the current position is refined by inverse
// compositional Gauss-Newton on translation only. Both patches are normalized to zero mean and unit
// variance, so that exposure changes do not count.

#include <Eigen/Core>
#include <opencv2/core/mat.hpp>

namespace blindnav::match {

enum class PatchAlignment {
    aligned,         // the position was refined
    mismatch,        // the patches do not agree (diverged, moved too far, or low correlation)
    not_applicable,  // too near a border, too little texture, or a degenerate warp
};

struct PatchAlignmentOptions {
    int max_iterations = 15;
    double converged_px = 0.01;  // step size that ends the iterations
    double max_shift_px = 2.0;   // from the starting position, current-level pixels
    double min_correlation = 0.8;
    double min_contrast = 3.0;  // grey-level standard deviation of the reference patch
};

inline constexpr int kAlignmentPatch = 8;  // pixels per side

// `reference` and `current` are 8-bit grey pyramid levels; `reference_px` and `current_px` pixel
// positions in them (pixel centres at integers). `affine` maps reference-level offsets to
// current-level offsets. On `aligned`, `current_px` holds the refined position; otherwise it is
// left as it was.
PatchAlignment align_patch(const cv::Mat& reference, const Eigen::Vector2d& reference_px,
                           const Eigen::Matrix2d& affine, const cv::Mat& current, Eigen::Vector2d& current_px,
                           const PatchAlignmentOptions& options = {});

}  // namespace blindnav::match
