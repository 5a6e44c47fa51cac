#pragma once
// Trajectory error with the conventions of the TUM benchmark and evo:
//  - ATE: positions of associated poses after aligning the estimate to the ground truth
//    (evo_ape --align [--correct_scale]); error per pose is |p_gt - T(p_est)|.
//  - RPE: for pose pairs (i, j) `delta` apart, the error of the relative motion,
//    E = (Q_i^-1 Q_j)^-1 (P_i^-1 P_j), with P the aligned estimate (evo_rpe, translation part;
//    the rotation angle of E is reported beside it).

#include <cstddef>
#include <vector>

#include "core/common/sim3.hpp"
#include "core/eval/alignment.hpp"
#include "core/eval/association.hpp"
#include "core/io/trajectory_io.hpp"

namespace blindnav::eval {

struct ErrorStats {
    double rmse = 0, mean = 0, median = 0, max = 0, min = 0, std = 0;
    std::size_t count = 0;
};

ErrorStats summarize(const std::vector<double>& errors);

// The value at rank round(q * (n - 1)) of the sorted values (q in [0, 1]): the upper of the two
// middle values for q = 0.5 and an even n. Throws on an empty vector.
double percentile(std::vector<double> values, double q);

struct AteOptions {
    AlignMode align = AlignMode::sim3;  // the monocular default
    double max_dt = 0.02;               // association window, seconds
};

struct AteResult {
    ErrorStats stats;
    Sim3 alignment;  // maps the estimate into the ground-truth frame
    std::vector<Association> pairs;
    std::vector<double> errors;  // per pair, metres
};

// Throws blindnav::Error when fewer than 3 poses associate.
AteResult absolute_trajectory_error(const io::Trajectory& gt, const io::Trajectory& est,
                                    const AteOptions& options);

enum class DeltaUnit { frames, metres };

struct RpeOptions {
    AlignMode align = AlignMode::sim3;
    double max_dt = 0.02;
    double delta = 1;
    DeltaUnit unit = DeltaUnit::frames;
};

struct RpeResult {
    ErrorStats translation;   // metres, over pairs
    ErrorStats rotation_deg;  // degrees, over pairs
    Sim3 alignment;
    std::size_t matched = 0;
};

RpeResult relative_pose_error(const io::Trajectory& gt, const io::Trajectory& est, const RpeOptions& options);

}  // namespace blindnav::eval
