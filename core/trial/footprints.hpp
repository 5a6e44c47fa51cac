#pragma once
// What a walker can bump into, seen from above: the foot of every upright surface of the simulated
// world (walls, boxes, posts, obstacle boards) as a ground segment.

#include <vector>

#include <Eigen/Core>

#include "core/sim/world.hpp"

namespace blindnav::trial {

struct Footprint {
    Eigen::Vector2d a, b;  // ground metres (x, z)
    int obstacle = -1;     // index into World::obstacles, or -1 for structure
};

// Upright surfaces (normal within 10 degrees of level) that stand between the floor and the knee
// (their lowest point below 0.5 m) and rise above the hip (their highest above 0.8 m).
std::vector<Footprint> footprints(const sim::World& world);

// The nearest footprint to `p` and its distance; nothing when there is none.
struct NearestFootprint {
    const Footprint* footprint = nullptr;
    double distance = 0;
    Eigen::Vector2d closest = Eigen::Vector2d::Zero();
};
NearestFootprint nearest_footprint(const std::vector<Footprint>& all, const Eigen::Vector2d& p);

}  // namespace blindnav::trial
