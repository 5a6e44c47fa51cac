#pragma once
// The floor under a route map: it fixes "up", which a monocular map does not know, and, with the
// eye height, the metric scale (issue 7's automatic way). Every metre the user hears depends on the
// camera height found here, so the fit is made for the maps SLAM really gives:
// - the floor is a small share of the map points (walls are richer in texture), so plane hypotheses
//   are drawn from the lowest points only and must lie close to the "up" of the camera path;
// - a monocular map drifts in scale by a few per cent along a route, so the floor is not one plane
//   at one height under the whole path: the camera height is measured under each keyframe, against
//   the floor points around it, and the median of those is the route's height. Their spread says how
//   far the scale drifts along the route (reported by verify).

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/data/map.hpp"

namespace blindnav::guidance {

struct Plane {
    Eigen::Vector3d normal = Eigen::Vector3d::UnitY();  // unit, pointing up (towards the cameras)
    double offset = 0;                                  // plane: normal . x + offset = 0
    double signed_distance(const Eigen::Vector3d& x) const { return normal.dot(x) + offset; }
};

struct FloorFit {
    Plane plane;         // the best single plane (its normal is the map's "up")
    int inliers = 0;     // map points on it
    int candidates = 0;  // map points below the camera path
    // The camera height above the floor, map units: the median of the keyframes' heights over the
    // floor around them and over the floor they see, when enough keyframes have floor points around
    // them; else the keyframes' median height above `plane`.
    double camera_height_units = 0;
    int local_heights = 0;  // keyframes with a height over the floor around them
    int ahead_heights = 0;  // keyframes with a height over the floor they see
    // Per keyframe of the route, in recording order: its height over the floor around it, map
    // units; 0 where it had too few floor points around it.
    std::vector<double> keyframe_heights;
    int keyframes = 0;  // keyframes of the route
    // (90th - 10th percentile) / (2 median) of the local heights, smoothed along the route so that
    // the head's bob does not count: the drift of the map's scale, plus or minus.
    double height_spread = 0;
};

struct FloorFitOptions {
    int iterations = 1000;      // RANSAC hypotheses
    double max_tilt_deg = 10;   // from the camera path's "up"
    double tolerance = 0.03;    // inlier distance, share of the camera height (~5 cm)
    double local_radius = 0.6;  // floor points around a keyframe, share of the camera height
    // Floor points of the same pass only: mapped within this many seconds of the keyframe. Where a
    // route comes back over its start without a loop closure, the floor seen at the end can lie
    // apart from the cameras of the start, by the drift of the whole loop.
    double local_time_window = 8;
    double local_window = 0.05;    // densest height band under a keyframe, share of the height
    int min_local_points = 8;      // in that band
    int min_ahead_points = 20;     // in that band, among the points a keyframe sees
    double min_local_share = 0.2;  // keyframes with a local height, to use their median
    int spread_window = 5;         // local heights (keyframes in a row) smoothed for the spread
    // The keyframes and points of this map segment only (Keyframe::segment: the parts of a route
    // that never met have coordinates of their own); -1: the whole map.
    int segment = -1;
};

// Nothing when no floor has enough support (a map without a visible floor); `reason` says why.
std::optional<FloorFit> fit_floor(const data::Map& map, std::string* reason = nullptr,
                                  const FloorFitOptions& options = {});

}  // namespace blindnav::guidance
