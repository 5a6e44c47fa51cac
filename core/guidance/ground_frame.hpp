#pragma once
// The ground plane of a route map, in metres. A monocular map knows neither "up" nor its scale: the
// floor plane fitted to the map gives the first, the eye height (or a tape measure) the second.
// Ground coordinates (a, b) follow core/geometry/ground_plane.hpp: seen from above, the right hand
// of a walker facing f is right_of(f); this holds because b = a x up.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "core/data/map.hpp"

namespace blindnav::guidance {

struct Plane {
    Eigen::Vector3d normal = Eigen::Vector3d::UnitY();  // unit, pointing up (towards the cameras)
    double offset = 0;                                  // plane: normal . x + offset = 0
    double signed_distance(const Eigen::Vector3d& x) const { return normal.dot(x) + offset; }
};

class GroundFrame {
  public:
    GroundFrame() = default;
    // `up` unit; `a` any direction in the plane; positions are scaled by `metres_per_unit`.
    GroundFrame(const Eigen::Vector3d& origin, const Eigen::Vector3d& up, const Eigen::Vector3d& a,
                double metres_per_unit);
    // The simulator's world: y up, ground (x, z), metres.
    static GroundFrame world_y_up();

    Eigen::Vector2d to_ground(const Eigen::Vector3d& p) const;                // metres
    Eigen::Vector2d heading(const Eigen::Isometry3d& camera_to_world) const;  // unit, ground plane
    double height(const Eigen::Vector3d& p) const;  // metres above the origin's plane
    double metres_per_unit() const { return scale_; }
    const Eigen::Vector3d& up() const { return up_; }

  private:
    Eigen::Vector3d origin_ = Eigen::Vector3d::Zero(), up_ = Eigen::Vector3d::UnitY();
    Eigen::Vector3d a_ = Eigen::Vector3d::UnitX(), b_ = Eigen::Vector3d::UnitZ();
    double scale_ = 1.0;
};

struct FloorFit {
    Plane plane;
    int inliers = 0;
    int candidates = 0;
    double camera_height_units = 0;  // median height of the keyframe centres above the floor
};

// RANSAC plane through the map points below the camera path whose normal is near the cameras'
// mean "up"; nothing when no such plane has enough support (a map without a visible floor).
std::optional<FloorFit> fit_floor(const data::Map& map, std::string* reason = nullptr);

// The route's ground frame: floor from fit_floor, scale from the eye height (automatic scale, the
// issue's way 1), origin at the first keyframe's foot point.
std::optional<GroundFrame> ground_frame_from_eye_height(const data::Map& map, double eye_height_m,
                                                        std::string* reason = nullptr);
// The same floor and origin with the scale given (check points or a set value: map_scale.hpp).
std::optional<GroundFrame> ground_frame_with_scale(const data::Map& map, double metres_per_unit,
                                                   std::string* reason = nullptr);

}  // namespace blindnav::guidance
