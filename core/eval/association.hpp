#pragma once
// Pairs the poses of two trajectories by timestamp, as the TUM benchmark's associate.py does:
// candidate pairs closer than max_dt, taken greedily from the closest, each pose used once.

#include <cstddef>
#include <utility>
#include <vector>

#include "core/io/trajectory_io.hpp"

namespace blindnav::eval {

struct Association {
    std::size_t gt = 0;   // index into the ground truth
    std::size_t est = 0;  // index into the estimate
};

// Result is ordered by ground-truth time. Neither input needs to be sorted.
std::vector<Association> associate(const io::Trajectory& gt, const io::Trajectory& est, double max_dt);

}  // namespace blindnav::eval
