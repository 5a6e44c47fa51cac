#include "core/guidance/obstacle_distance.hpp"

namespace blindnav::guidance {

std::optional<ObstacleEstimate> estimate_obstacle(const GroundFrame& frame,
                                                  const camera::PinholeCamera& camera,
                                                  const Eigen::Isometry3d& camera_to_world,
                                                  const ImageBox& box, const Route& route,
                                                  double user_route_s, const ObstacleOptions& options) {
    const double bottom = box.y + box.height;
    if (bottom >= camera.height() - 2)
        return std::nullopt;  // the foot is cut off
    const Eigen::Vector2d foot_pixel(box.x + box.width / 2, bottom);
    const Eigen::Vector2d n = camera.undistort_pixel(foot_pixel);
    const Eigen::Vector3d ray = camera_to_world.linear() * Eigen::Vector3d(n.x(), n.y(), 1.0);
    const Eigen::Vector3d c = camera_to_world.translation();
    // Heights in metres above the floor plane through the ground frame's origin.
    const double h = frame.height(c);
    const double drop = frame.height(c + ray) - h;  // height change per unit of ray
    if (!(h > 0) || !(drop < -1e-9))
        return std::nullopt;
    return estimate_obstacle_at(frame, camera_to_world, c + (-h / drop) * ray, route, user_route_s, options);
}

std::optional<ObstacleEstimate> estimate_obstacle_at(const GroundFrame& frame,
                                                     const Eigen::Isometry3d& camera_to_world,
                                                     const Eigen::Vector3d& where, const Route& route,
                                                     double user_route_s, const ObstacleOptions& options) {
    const ObstacleEstimate e = estimate_obstacle_on_ground(
        frame.to_ground(where), frame.to_ground(camera_to_world.translation()), route, user_route_s, options);
    if (!(e.distance_m <= options.max_distance_m))
        return std::nullopt;
    return e;
}

std::optional<ObstacleEstimate> estimate_obstacle_towards(
    const GroundFrame& frame, const Eigen::Isometry3d& camera_to_world, const Eigen::Vector3d& where,
    const Eigen::Vector3d& bearing, const Route& route, double user_route_s, const ObstacleOptions& options) {
    const Eigen::Vector3d c = camera_to_world.translation();
    const Eigen::Vector2d user = frame.to_ground(c);
    const Eigen::Vector2d direction = frame.to_ground(c + bearing) - user;
    const double distance = (frame.to_ground(where) - user).norm();
    if (direction.norm() < 1e-9 || !(distance <= options.max_distance_m))
        return std::nullopt;  // looking straight down or up: no direction on the ground
    return estimate_obstacle_on_ground(user + distance * direction.normalized(), user, route, user_route_s,
                                       options);
}

ObstacleEstimate estimate_obstacle_on_ground(const Eigen::Vector2d& ground, const Eigen::Vector2d& user,
                                             const Route& route, double user_route_s,
                                             const ObstacleOptions& options) {
    ObstacleEstimate e;
    e.ground = ground;
    e.distance_m = (ground - user).norm();
    const geometry::PolylineProjection p =
        route.dense().project_within(e.ground, user_route_s - 0.5, user_route_s + 10.0);
    e.on_path = p.distance < options.path_half_width_m && p.arc_length > user_route_s;
    return e;
}

}  // namespace blindnav::guidance
