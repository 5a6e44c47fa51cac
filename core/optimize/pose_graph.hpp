#pragma once
// Pose-graph optimization over similarity transforms (world-to-camera Sim(3), one per keyframe), as
// loop closing needs it: a monocular map drifts in scale as well as in pose, so each keyframe may
// be rescaled. Edges hold the relative transform S_i * S_j^-1 measured before the loop was found,
// and the loop edge the relative transform the loop says it should be; the optimization spreads the
// loop's correction along the route instead of tearing the map at the loop.

#include <cstddef>
#include <vector>

#include "core/common/sim3.hpp"

namespace blindnav::optimize {

struct PoseGraphEdge {
    std::size_t i = 0, j = 0;
    Sim3 measured;  // S_i * S_j^-1
    double weight = 1.0;
};

// Optimizes `poses` (world-to-camera similarities) in place; `fixed` is held still (the oldest
// keyframe: it anchors the map's frame). Returns false when the solver failed (poses unchanged).
bool optimize_pose_graph(std::vector<Sim3>& poses, const std::vector<PoseGraphEdge>& edges, std::size_t fixed,
                         int iterations = 20);

}  // namespace blindnav::optimize
