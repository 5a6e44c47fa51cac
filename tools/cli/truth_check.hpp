#pragma once
// What limits a recorded synthetic map: its observations, or the way it was built. The scene's
// depth gives every map point its true position; from it come
//  - the error of each observation against the truth (pixels, per pyramid level), and
//  - the drift left by a global adjustment that starts from the truth (true keyframe poses and
//    points) with the map's own observations. When that drift is near the recorded one, the map
//    is as good as its observations allow: better estimation cannot help, better features can.
// Offline evaluation only (it renders the scene once per keyframe).

#include <vector>

#include "core/common/sim3.hpp"
#include "core/data/map.hpp"
#include "core/sim/simulation.hpp"

namespace blindnav::cli {

struct TruthCheck {
    std::vector<double> median_error_px;  // per pyramid level, of the observations against the truth
    double share_beyond_3_sigma = 0;      // of all observations: 3 level-scaled pixels or more
    int points = 0;                       // points given a true position
    // Errors that a whole frame shares: the RMS over keyframes of the mean error vector of a
    // keyframe's observations (those within 3 sigma), and what independent errors of the same
    // size would give. A common error well above the expected one drives drift (see the note of
    // 2026-12-17 in issue 4: shuffling the errors between frames removes most of it).
    double frame_mean_error_px = 0, frame_mean_expected_px = 0;
    double keyframe_ate_m = 0;     // the recorded keyframes against the truth
    double truth_start_ate_m = 0;  // the keyframes after an adjustment started from the truth
};

// `estimate_to_truth` is the Sim(3) alignment of the recorded trajectory with the truth;
// `level_sigma2` the pixel variance of each pyramid level (the adjustment's weights).
TruthCheck check_against_truth(const sim::Simulation& simulation, const data::Map& map,
                               const Sim3& estimate_to_truth, const std::vector<double>& level_sigma2);

}  // namespace blindnav::cli
