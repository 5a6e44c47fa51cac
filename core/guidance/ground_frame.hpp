#pragma once
// The ground plane of a route map, in metres. A monocular map knows neither "up" nor its scale: the
// floor plane fitted to the map gives the first, the eye height (or a tape measure) the second.
// Ground coordinates (a, b) follow core/geometry/ground_plane.hpp: seen from above, the right hand
// of a walker facing f is right_of(f); this holds because b = a x up.

#include <optional>
#include <string>

#include <Eigen/Geometry>

#include "core/data/map.hpp"
#include "core/guidance/floor_fit.hpp"

namespace blindnav::guidance {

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

// The route's ground frame on `floor` (its normal is up), origin under the first keyframe (of
// `segment` when it is not -1: the floor was then fitted to that segment).
GroundFrame ground_frame_on_floor(const data::Map& map, const FloorFit& floor, double metres_per_unit,
                                  int segment = -1);
// The route's ground frame: floor from fit_floor, scale from the eye height (automatic scale, the
// issue's way 1), origin under the first keyframe.
std::optional<GroundFrame> ground_frame_from_eye_height(const data::Map& map, double eye_height_m,
                                                        std::string* reason = nullptr);

}  // namespace blindnav::guidance
