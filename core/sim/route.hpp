#pragma once
// Route shapes for synthetic walks: named polylines in the ground plane (x, z), starting at the
// origin and heading +z, and the smoothed centre path a walker follows round the corners.

#include <string>
#include <vector>

#include <Eigen/Core>

namespace blindnav::sim {

// "straight" (11 m), "L", "U", "square" (a loop closing on itself), "zigzag".
std::vector<Eigen::Vector2d> named_route(const std::string& name);
const std::vector<std::string>& route_names();

// Replaces each inner corner by a circular arc (radius limited by the neighbouring segments) and
// samples the result every `step` metres: the path a walker's feet take round a corner.
std::vector<Eigen::Vector2d> rounded_path(const std::vector<Eigen::Vector2d>& route, double radius,
                                          double step);

}  // namespace blindnav::sim
