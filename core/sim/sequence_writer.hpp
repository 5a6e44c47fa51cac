#pragma once
// Writes a pass as a TUM RGB-D folder: rgb/NNNNNN.png, rgb.txt, groundtruth.txt (camera-to-world,
// metres), camera.yaml (ORB-SLAM form) and scene.json (route, obstacles, per-frame labels).

#include <functional>
#include <string>

#include "core/sim/simulation.hpp"

namespace blindnav::sim {

struct WriteOptions {
    bool images = true;  // false: only ground truth and labels
    // Called after each frame with (done, total), for progress output.
    std::function<void(std::size_t, std::size_t)> progress;
};

// Renders and writes one pass into `dir` (created if needed). Throws blindnav::Error on I/O errors.
void write_pass(Simulation& sim, Pass pass, const std::string& dir, const WriteOptions& options = {});

}  // namespace blindnav::sim
