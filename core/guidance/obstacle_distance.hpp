#pragma once
// How far away a detected obstacle stands, and whether it is on the path ahead. The distance comes
// from where the box meets the floor: the ray through the middle of the box's bottom edge, cut with
// the map's floor plane (people, chairs, bicycles, dogs stand on it). It needs the floor and scale
// of the ground frame, nothing the detector does not give. When the foot is not on the floor or not
// in view, obstacle_depth.hpp triangulates the features inside the box instead (obstacles are
// usually not in the map, which was recorded without them, so its points do not help).

#include <optional>

#include <Eigen/Geometry>

#include "core/camera/pinhole_camera.hpp"
#include "core/guidance/ground_frame.hpp"
#include "core/guidance/route.hpp"

namespace blindnav::guidance {

struct ImageBox {
    double x = 0, y = 0, width = 0, height = 0;  // pixels of the (distorted) camera image
};

struct ObstacleEstimate {
    double distance_m = 0;                             // horizontal, from the camera
    Eigen::Vector2d ground = Eigen::Vector2d::Zero();  // where it stands, ground metres
    bool on_path = false;                              // within the path's half width, ahead of the user
};

struct ObstacleOptions {
    double path_half_width_m = 0.6;
    double max_distance_m = 15;  // a floor point further than this is too unsure to use
};

// Nothing when the box's bottom edge lies at or above the horizon (no floor point) or the box is
// cut by the image's lower border (its foot is not in view).
std::optional<ObstacleEstimate> estimate_obstacle(const GroundFrame& frame,
                                                  const camera::PinholeCamera& camera,
                                                  const Eigen::Isometry3d& camera_to_world,
                                                  const ImageBox& box, const Route& route,
                                                  double user_route_s, const ObstacleOptions& options = {});

// The same for an obstacle whose place is known in the map frame (obstacle_depth.hpp).
std::optional<ObstacleEstimate> estimate_obstacle_at(const GroundFrame& frame,
                                                     const Eigen::Isometry3d& camera_to_world,
                                                     const Eigen::Vector3d& where, const Route& route,
                                                     double user_route_s,
                                                     const ObstacleOptions& options = {});

// The same for an obstacle as far away as `where` (map frame) in the direction of `bearing` (a map
// frame ray from the camera): the distance of the nearest part found, the direction of the whole.
std::optional<ObstacleEstimate> estimate_obstacle_towards(const GroundFrame& frame,
                                                          const Eigen::Isometry3d& camera_to_world,
                                                          const Eigen::Vector3d& where,
                                                          const Eigen::Vector3d& bearing, const Route& route,
                                                          double user_route_s,
                                                          const ObstacleOptions& options = {});

// The same for a ground point (a tracked obstacle's filtered place), seen from `user` (ground metres).
ObstacleEstimate estimate_obstacle_on_ground(const Eigen::Vector2d& ground, const Eigen::Vector2d& user,
                                             const Route& route, double user_route_s,
                                             const ObstacleOptions& options = {});

}  // namespace blindnav::guidance
