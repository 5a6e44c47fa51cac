#include "core/guidance/ground_frame.hpp"

namespace blindnav::guidance {
GroundFrame::GroundFrame(const Eigen::Vector3d& origin, const Eigen::Vector3d& up, const Eigen::Vector3d& a,
                         double metres_per_unit)
    : origin_(origin), up_(up.normalized()), scale_(metres_per_unit) {
    a_ = (a - a.dot(up_) * up_).normalized();
    b_ = a_.cross(up_);
}

GroundFrame GroundFrame::world_y_up() {
    return GroundFrame(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitX(), 1.0);
}

Eigen::Vector2d GroundFrame::to_ground(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d d = p - origin_;
    return scale_ * Eigen::Vector2d(d.dot(a_), d.dot(b_));
}

Eigen::Vector2d GroundFrame::heading(const Eigen::Isometry3d& camera_to_world) const {
    const Eigen::Vector3d z = camera_to_world.linear().col(2);
    return Eigen::Vector2d(z.dot(a_), z.dot(b_)).normalized();
}

double GroundFrame::height(const Eigen::Vector3d& p) const {
    return scale_ * (p - origin_).dot(up_);
}

GroundFrame ground_frame_on_floor(const data::Map& map, const FloorFit& floor, double metres_per_unit,
                                  int segment) {
    const auto order = segment < 0 ? map.keyframes_in_order() : map.keyframes_in_order(segment);
    const data::Keyframe* first = map.keyframe(order.front());
    // The floor at the route's camera height under the first keyframe: heights then agree with
    // the scale (a camera is at the eye height), also where the map's scale drifts.
    const Eigen::Vector3d origin = first->centre() - floor.camera_height_units * floor.plane.normal;
    const Eigen::Vector3d a = first->camera_to_world().linear().col(0);
    return GroundFrame(origin, floor.plane.normal, a, metres_per_unit);
}

std::optional<GroundFrame> ground_frame_from_eye_height(const data::Map& map, double eye_height_m,
                                                        std::string* reason) {
    const auto floor = fit_floor(map, reason);
    if (!floor)
        return std::nullopt;
    return ground_frame_on_floor(map, *floor, eye_height_m / floor->camera_height_units);
}

}  // namespace blindnav::guidance
